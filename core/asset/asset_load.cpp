#include "asset_load.hpp"

#include <assimp/GltfMaterial.h>
#include <assimp/commonMetaData.h>
#include <assimp/DefaultLogger.hpp>
#include <assimp/Importer.hpp>
#include <assimp/LogStream.hpp>
#include <assimp/config.h>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "domain.hpp"
#include "gltf_json.hpp"
#include "import_guard.hpp"

namespace lobefx {

const char* name(TextureWrap w) {
  switch (w) {
    case TextureWrap::repeat: return "repeat";
    case TextureWrap::clamp: return "clamp";
    case TextureWrap::mirror: return "mirror";
  }
  return "?";
}

std::size_t LoadedAsset::triangles() const {
  std::size_t t = 0;
  for (const auto& m : meshes) t += m.triangles();
  return t;
}

namespace {

namespace fs = std::filesystem;

// Assimp's warnings and errors while it reads: its DefaultLogger, this
// stream attached for the object's life.
class AssimpLog : public Assimp::LogStream {
 public:
  static constexpr unsigned kSeverity = Assimp::Logger::Warn | Assimp::Logger::Err;
  AssimpLog() {
    if (Assimp::DefaultLogger::isNullLogger()) Assimp::DefaultLogger::create(nullptr, Assimp::Logger::NORMAL, 0);
    Assimp::DefaultLogger::get()->attachStream(this, kSeverity);
  }
  ~AssimpLog() override { Assimp::DefaultLogger::get()->detachStream(this, kSeverity); }
  AssimpLog(const AssimpLog&) = delete;
  AssimpLog& operator=(const AssimpLog&) = delete;
  void write(const char* m) override {
    std::string s(m ? m : "");
    if (const auto at = s.find(": "); at != std::string::npos && at < 16) s.erase(0, at + 2);  // "Warn,  T0: "
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    if (!s.empty() && std::find(lines.begin(), lines.end(), s) == lines.end()) lines.push_back(s);
  }
  std::vector<std::string> lines;
};

constexpr unsigned kReadFlags = aiProcess_Triangulate | aiProcess_SortByPType | aiProcess_ValidateDataStructure;

std::string mesh_label(const aiMesh* m, unsigned i) {
  return "mesh " + std::to_string(i) + (m->mName.length ? " ('" + echo(m->mName.C_Str()) + "')" : std::string());
}

std::string vec_text(double x, double y, double z) {
  return "(" + format_double(x) + ", " + format_double(y) + ", " + format_double(z) + ")";
}

// Positions and UVs finite, some triangles: the frame cannot trace the rest.
void check_meshes(const std::string& file, const aiScene* s) {
  std::size_t triangles = 0;
  for (unsigned i = 0; i < s->mNumMeshes; ++i) {
    const aiMesh* m = s->mMeshes[i];
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D& p = m->mVertices[v];
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw AssetError(file, mesh_label(m, i) + ": vertex " + std::to_string(v) + " position " +
                                   vec_text(p.x, p.y, p.z) + " is not finite");
      for (unsigned c = 0; c < AI_MAX_NUMBER_OF_TEXTURECOORDS && m->mTextureCoords[c]; ++c) {
        const aiVector3D& t = m->mTextureCoords[c][v];
        if (!std::isfinite(t.x) || !std::isfinite(t.y))
          throw AssetError(file, mesh_label(m, i) + ": vertex " + std::to_string(v) + " UV set " + std::to_string(c) +
                                     " (" + format_double(t.x) + ", " + format_double(t.y) + ") is not finite");
      }
    }
    if (m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) triangles += m->mNumFaces;
  }
  if (triangles == 0) throw AssetError(file, "no triangles to render (only points, lines or no meshes)");
  if (triangles > AssetLimits::kTrianglesMax)
    throw AssetError(file, std::to_string(triangles) + " triangles; allowed: at most " +
                               std::to_string(AssetLimits::kTrianglesMax));
}

std::optional<double> get_real(const aiMaterial* m, const char* key, unsigned type, unsigned idx) {
  ai_real v = 0;
  if (m->Get(key, type, idx, v) != AI_SUCCESS) return std::nullopt;
  return static_cast<double>(v);
}

std::optional<Vec3> get_colour(const aiMaterial* m, const char* key, unsigned type, unsigned idx) {
  aiColor3D c;
  if (m->Get(key, type, idx, c) != AI_SUCCESS) return std::nullopt;
  return Vec3{c.r, c.g, c.b};
}

TextureWrap wrap_of(int mode) {
  switch (mode) {
    case aiTextureMapMode_Clamp:
    case aiTextureMapMode_Decal: return TextureWrap::clamp;
    case aiTextureMapMode_Mirror: return TextureWrap::mirror;
    default: return TextureWrap::repeat;
  }
}

std::optional<AssetTextureRef> texture_of(const aiMaterial* m, aiTextureType type, unsigned idx, const fs::path& dir) {
  aiString p;
  if (m->Get(AI_MATKEY_TEXTURE(type, idx), p) != AI_SUCCESS || p.length == 0) return std::nullopt;
  AssetTextureRef t;
  t.given = p.C_Str();
  if (t.given.front() == '*') {
    t.path = t.given;
  } else {
    std::string q = t.given;
    std::replace(q.begin(), q.end(), '\\', '/');  // Windows-written OBJ/MTL paths
    const fs::path fp(q);
    t.path = (fp.is_absolute() ? fp : dir / fp).lexically_normal().string();
  }
  int uv = 0;
  if (m->Get(AI_MATKEY_UVWSRC(type, idx), uv) == AI_SUCCESS && uv >= 0) t.uv = static_cast<unsigned>(uv);
  int mode = aiTextureMapMode_Wrap;
  if (m->Get(AI_MATKEY_MAPPINGMODE_U(type, idx), mode) == AI_SUCCESS) t.wrap_u = wrap_of(mode);
  mode = aiTextureMapMode_Wrap;
  if (m->Get(AI_MATKEY_MAPPINGMODE_V(type, idx), mode) == AI_SUCCESS) t.wrap_v = wrap_of(mode);
  aiUVTransform tr;
  if (m->Get(AI_MATKEY_UVTRANSFORM(type, idx), tr) == AI_SUCCESS)
    t.transformed = tr.mTranslation.x != 0 || tr.mTranslation.y != 0 || tr.mScaling.x != 1 || tr.mScaling.y != 1 ||
                    tr.mRotation != 0;
  return t;
}

AssetMaterial read_material(const aiMaterial* m, unsigned index, bool gltf, unsigned count, const fs::path& dir) {
  AssetMaterial a;
  a.index = a.source_index = index;
  aiString nm;
  if (m->Get(AI_MATKEY_NAME, nm) == AI_SUCCESS) a.name = nm.C_Str();
  // Assimp adds a material of its own: glTF 2.0's unnamed last one, the
  // others' DefaultMaterial.
  a.assimp_default = a.name == AI_DEFAULT_MATERIAL_NAME || (gltf && a.name.empty() && index + 1 == count);
  if (gltf) {
    a.roughness = get_real(m, AI_MATKEY_ROUGHNESS_FACTOR);
    a.metallic = get_real(m, AI_MATKEY_METALLIC_FACTOR);
    a.glossiness = get_real(m, AI_MATKEY_GLOSSINESS_FACTOR);
    a.metallic_roughness_texture = texture_of(m, AI_MATKEY_GLTF_PBRMETALLICROUGHNESS_METALLICROUGHNESS_TEXTURE, dir);
    if (a.glossiness) a.specular_glossiness_texture = texture_of(m, aiTextureType_SPECULAR, 0, dir);
    a.clearcoat = get_real(m, AI_MATKEY_CLEARCOAT_FACTOR);
    a.clearcoat_roughness = get_real(m, AI_MATKEY_CLEARCOAT_ROUGHNESS_FACTOR);
    a.clearcoat_texture = texture_of(m, AI_MATKEY_CLEARCOAT_TEXTURE, dir);
    a.clearcoat_roughness_texture = texture_of(m, AI_MATKEY_CLEARCOAT_ROUGHNESS_TEXTURE, dir);
  } else {
    a.specular_colour = get_colour(m, AI_MATKEY_COLOR_SPECULAR);
    a.shininess = get_real(m, AI_MATKEY_SHININESS);
    a.shininess_texture = texture_of(m, aiTextureType_SHININESS, 0, dir);
  }
  return a;
}

Vec3 transform_point(const aiMatrix4x4& t, const aiVector3D& p) {
  const aiVector3D q = t * p;
  return {q.x, q.y, q.z};
}
Vec3 unit(const Vec3& v) {
  const double l = norm(v);
  return l > 0 ? (1 / l) * v : v;
}
Vec3 transform_dir(const aiMatrix4x4& t, const aiVector3D& d) {
  const aiMatrix3x3 r(t);
  const aiVector3D q = r * d;
  return unit({q.x, q.y, q.z});
}

// Every mesh a node places, in world space (a mesh placed twice, twice).
void place_meshes(const aiScene* s, const aiNode* node, const aiMatrix4x4& parent, LoadedAsset& out,
                  std::size_t& zero_normals) {
  const aiMatrix4x4 world = parent * node->mTransformation;
  aiMatrix3x3 nrm(world);
  nrm.Inverse().Transpose();
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* m = s->mMeshes[node->mMeshes[k]];
    if (!(m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE)) continue;
    AssetMesh am;
    am.name = m->mName.C_Str();
    am.material = m->mMaterialIndex;
    am.position.reserve(3 * m->mNumVertices);
    am.normal.reserve(3 * m->mNumVertices);
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D p = world * m->mVertices[v];
      am.position.insert(am.position.end(), {p.x, p.y, p.z});
      const aiVector3D n = m->mNormals ? nrm * m->mNormals[v] : aiVector3D(0, 0, 0);
      const double l = std::sqrt(double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z);
      if (l > 0 && std::isfinite(l)) {
        am.normal.insert(am.normal.end(), {static_cast<float>(n.x / l), static_cast<float>(n.y / l),
                                           static_cast<float>(n.z / l)});
      } else {
        am.normal.insert(am.normal.end(), {0.f, 0.f, 0.f});  // from the faces below
      }
    }
    for (unsigned c = 0; c < AI_MAX_NUMBER_OF_TEXTURECOORDS && m->mTextureCoords[c]; ++c) {
      std::vector<float> uv;
      uv.reserve(2 * m->mNumVertices);
      for (unsigned v = 0; v < m->mNumVertices; ++v)
        uv.insert(uv.end(), {m->mTextureCoords[c][v].x, m->mTextureCoords[c][v].y});
      am.uv.push_back(std::move(uv));
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;
      am.index.insert(am.index.end(), {face.mIndices[0], face.mIndices[1], face.mIndices[2]});
    }
    // A zero (or non-finite) normal: the sum of its triangles' face normals.
    std::vector<double> acc;
    for (std::size_t v = 0; v < am.vertices(); ++v) {
      if (am.normal[3 * v] != 0 || am.normal[3 * v + 1] != 0 || am.normal[3 * v + 2] != 0) continue;
      if (acc.empty()) {
        acc.assign(am.normal.size(), 0.0);
        for (std::size_t t = 0; t < am.triangles(); ++t) {
          const std::uint32_t* ix = &am.index[3 * t];
          auto P = [&](int j) {
            return Vec3{am.position[3 * ix[j]], am.position[3 * ix[j] + 1], am.position[3 * ix[j] + 2]};
          };
          const Vec3 fn = cross(P(1) - P(0), P(2) - P(0));
          for (int j = 0; j < 3; ++j) {
            acc[3 * ix[j]] += fn.x, acc[3 * ix[j] + 1] += fn.y, acc[3 * ix[j] + 2] += fn.z;
          }
        }
      }
      const Vec3 n = unit({acc[3 * v], acc[3 * v + 1], acc[3 * v + 2]});
      am.normal[3 * v] = static_cast<float>(n.x), am.normal[3 * v + 1] = static_cast<float>(n.y),
                am.normal[3 * v + 2] = static_cast<float>(n.z);
      ++zero_normals;
    }
    out.meshes.push_back(std::move(am));
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) place_meshes(s, node->mChildren[c], world, out, zero_normals);
}

aiMatrix4x4 world_of(const aiScene* s, const aiString& name) {
  aiMatrix4x4 t;
  for (const aiNode* n = s->mRootNode->FindNode(name); n; n = n->mParent) t = n->mTransformation * t;
  return t;
}

}  // namespace

LoadedAsset load_asset(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw AssetError(path, "no such file");
  if (!fs::is_regular_file(path, ec)) throw AssetError(path, "not a regular file");
  if (const std::string why = trial_import(path, kReadFlags); !why.empty())
    throw AssetError(path, "Assimp cannot read it: " + why);
  Assimp::Importer imp;
  imp.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  AssimpLog log;
  const aiScene* s = imp.ReadFile(path, kReadFlags);
  if (!s) throw AssetError(path, std::string("Assimp cannot read it: ") + imp.GetErrorString());
  // Faces Assimp drops for indices out of range: the asset is broken, not to be rendered without them.
  for (const std::string& l : log.lines)
    if (l.find("out-of-range indices") != std::string::npos)
      throw AssetError(path, "indices out of range (Assimp: " + l + ")");
  if (!s->mRootNode || (s->mFlags & AI_SCENE_FLAGS_INCOMPLETE) || s->mNumMeshes == 0)
    throw AssetError(path, "no triangle meshes to render (Assimp read an incomplete scene)");
  check_meshes(path, s);

  LoadedAsset a;
  a.file = path;
  for (const std::string& l : log.lines) a.warnings.push_back("Assimp: " + l);
  aiString fmt;
  a.format = s->mMetaData && s->mMetaData->Get(AI_METADATA_SOURCE_FORMAT, fmt) ? fmt.C_Str() : "";
  const bool gltf = a.format == "glTF2 Importer";
  if (gltf) a.format = "gltf";
  // Normals only where a mesh has none, named.
  std::string missing;
  for (unsigned i = 0; i < s->mNumMeshes; ++i)
    if (!s->mMeshes[i]->HasNormals()) missing += (missing.empty() ? "" : ", ") + mesh_label(s->mMeshes[i], i);
  if (!missing.empty()) {
    s = imp.ApplyPostProcessing(aiProcess_GenSmoothNormals);
    if (!s) throw AssetError(path, std::string("generating normals failed: ") + imp.GetErrorString());
    a.warnings.push_back("no vertex normals in " + missing + ": smooth normals generated (Assimp's GenSmoothNormals)");
  }

  const fs::path dir = fs::path(path).parent_path();
  for (unsigned i = 0; i < s->mNumMaterials; ++i)
    a.materials.push_back(read_material(s->mMaterials[i], i, gltf, s->mNumMaterials, dir));
  if (gltf) {
    // Assimp's materials are the file's in the order it read them, then its
    // own default: matched to the file's by that order, checked by name.
    const auto file = gltf_materials_in_read_order(path);
    bool match = file.size() + 1 == a.materials.size();
    for (std::size_t i = 0; match && i < file.size(); ++i) match = file[i].name == a.materials[i].name;
    if (match) {
      for (std::size_t i = 0; i < file.size(); ++i) {
        AssetMaterial& m = a.materials[i];
        m.source_index = static_cast<std::uint32_t>(file[i].file_index);
        m.specular_factor = file[i].specular.factor;
        m.specular_colour_factor = file[i].specular.colour;
      }
    } else if (!file.empty()) {
      a.warnings.push_back("the file's materials could not be matched to the " + std::to_string(a.materials.size() - 1) +
                           " Assimp read: material numbers are Assimp's, and KHR_materials_specular is not read");
    }
  }
  std::size_t zero_normals = 0;
  place_meshes(s, s->mRootNode, aiMatrix4x4(), a, zero_normals);
  if (zero_normals)
    a.warnings.push_back(std::to_string(zero_normals) +
                         " vertex normals of zero length or not finite: replaced by their triangles' face normals");
  if (a.meshes.empty() || a.triangles() == 0) throw AssetError(path, "no node places a triangle mesh");
  for (const auto& m : a.meshes)
    if (m.material < a.materials.size()) a.materials[m.material].used = true;

  constexpr double inf = std::numeric_limits<double>::infinity();
  a.lo = {inf, inf, inf};
  a.hi = {-inf, -inf, -inf};
  for (const auto& m : a.meshes)
    for (std::size_t v = 0; v < m.vertices(); ++v) {
      const Vec3 p{m.position[3 * v], m.position[3 * v + 1], m.position[3 * v + 2]};
      if (!is_finite(p)) throw AssetError(path, "a position is not finite after the node transforms");
      a.lo = {std::min(a.lo.x, p.x), std::min(a.lo.y, p.y), std::min(a.lo.z, p.z)};
      a.hi = {std::max(a.hi.x, p.x), std::max(a.hi.y, p.y), std::max(a.hi.z, p.z)};
    }

  // glTF: a camera or light sits at its node's origin looking down its -Z,
  // +Y up (Assimp 5.2 adds a node's translation to mPosition as well).
  for (unsigned i = 0; i < s->mNumCameras; ++i) {
    const aiCamera* c = s->mCameras[i];
    const aiMatrix4x4 w = world_of(s, c->mName);
    AssetCamera cam;
    cam.name = c->mName.C_Str();
    cam.position = gltf ? transform_point(w, aiVector3D(0, 0, 0)) : transform_point(w, c->mPosition);
    cam.forward = gltf ? transform_dir(w, aiVector3D(0, 0, -1)) : transform_dir(w, c->mLookAt);
    cam.up = gltf ? transform_dir(w, aiVector3D(0, 1, 0)) : transform_dir(w, c->mUp);
    cam.aspect = c->mAspect;
    cam.orthographic = c->mOrthographicWidth > 0;
    if (cam.orthographic) {
      cam.half_height = c->mOrthographicWidth / (c->mAspect > 0 ? c->mAspect : 1);
    } else if (gltf) {
      cam.yfov = c->mHorizontalFOV / (c->mAspect > 0 ? c->mAspect : 1);  // Assimp 5.2 stores yfov * aspect
    } else {
      const double asp = c->mAspect > 0 ? c->mAspect : 1;  // mHorizontalFOV: half the horizontal angle
      cam.yfov = 2 * std::atan(std::tan(c->mHorizontalFOV) / asp);
    }
    if (!is_finite(cam.position) || !is_finite(cam.forward) || norm(cam.forward) == 0 ||
        !(cam.orthographic ? cam.half_height > 0 : cam.yfov > 0 && cam.yfov < M_PI))
      throw AssetError(path, "camera " + std::to_string(i) + " ('" + echo(cam.name) + "') is degenerate");
    a.cameras.push_back(cam);
  }
  for (unsigned i = 0; i < s->mNumLights; ++i) {
    const aiLight* l = s->mLights[i];
    AssetLight al;
    al.name = l->mName.C_Str();
    if (l->mType == aiLightSource_DIRECTIONAL)
      al.kind = AssetLight::Kind::directional;
    else if (l->mType == aiLightSource_POINT)
      al.kind = AssetLight::Kind::point;
    else if (l->mType == aiLightSource_SPOT)
      al.kind = AssetLight::Kind::spot;
    else
      continue;  // ambient, area: no direction to shade with
    const aiMatrix4x4 w = world_of(s, l->mName);
    al.position = gltf ? transform_point(w, aiVector3D(0, 0, 0)) : transform_point(w, l->mPosition);
    al.direction = gltf ? transform_dir(w, aiVector3D(0, 0, -1)) : transform_dir(w, l->mDirection);
    al.outer_cone = l->mAngleOuterCone;
    if (!is_finite(al.position) || !is_finite(al.direction) ||
        (al.kind != AssetLight::Kind::point && norm(al.direction) == 0))
      throw AssetError(path, "light " + std::to_string(i) + " ('" + echo(al.name) + "') is degenerate");
    a.lights.push_back(al);
  }
  for (unsigned i = 0; i < s->mNumTextures; ++i) {
    const aiTexture* t = s->mTextures[i];
    EmbeddedTexture e;
    e.name = t->mFilename.C_Str();
    if (t->mHeight == 0) {
      const auto* b = reinterpret_cast<const std::uint8_t*>(t->pcData);
      e.bytes.assign(b, b + t->mWidth);
    } else {
      e.width = static_cast<int>(t->mWidth);
      e.height = static_cast<int>(t->mHeight);
      e.rgba.reserve(4 * std::size_t{t->mWidth} * t->mHeight);
      for (std::size_t k = 0; k < std::size_t{t->mWidth} * t->mHeight; ++k)
        e.rgba.insert(e.rgba.end(), {t->pcData[k].r, t->pcData[k].g, t->pcData[k].b, t->pcData[k].a});
    }
    a.textures.push_back(std::move(e));
  }
  return a;
}

}  // namespace lobefx
