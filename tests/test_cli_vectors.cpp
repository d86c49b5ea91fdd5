// `lobefx vectors`: golden vectors for another simulator. Vector i is cosim's
// random vector i of the seed, the expected outputs are the model's, the
// files agree with one another and with the manifest.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "cli_runner.hpp"
#include "cosim.hpp"

namespace {

namespace fs = std::filesystem;
using lobefx::testing_cli::Result;
using lobefx::testing_cli::run;
using J = nlohmann::json;

std::vector<std::string> lines(const fs::path& p) {
  std::ifstream f(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(f, l);) v.push_back(l);
  return v;
}

std::vector<long long> csv_row(const std::string& line) {
  std::vector<long long> v;
  std::stringstream s(line);
  for (std::string c; std::getline(s, c, ',');) v.push_back(std::stoll(c));
  return v;
}

TEST(CliVectors, FilesAreTheModelsOnCosimsVectors) {
  const fs::path d = fs::temp_directory_path() / "lobefx_test_vectors";
  fs::remove_all(d);
  const Result r = run({"vectors", "--config", "narrow", "--count", "300", "--seed", "9", "--directed", "--stages",
                        "--out", d.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  const J m = J::parse(std::ifstream(d / "vectors.json"));
  const auto model = lobefx::cosim::golden_model("narrow");
  const std::size_t nd = lobefx::cosim::directed_vectors(*model).size();
  EXPECT_EQ(m["kind"], "vectors");
  EXPECT_EQ(m["seed"], 9);
  EXPECT_EQ(m["directed_vectors"], nd);
  EXPECT_EQ(m["count"], nd + 300);
  EXPECT_EQ(m["latency"], 7);
  EXPECT_EQ(m["ports"]["in_nx"]["width"], 4);
  EXPECT_EQ(m["ports"]["out_y"]["direction"], "output");
  EXPECT_EQ(m["unit_hash"].get<std::string>().size(), 16u);
  EXPECT_TRUE(m["stages"].contains("theta2"));
  const auto csv = lines(d / "vectors.csv");
  ASSERT_EQ(csv.size(), nd + 301);
  EXPECT_EQ(csv[0].rfind("index,nx,ny,nz,hx,hy,hz,mat,n,y,out,", 0), 0u) << csv[0];
  const auto nx = lines(d / "nx.memh"), y = lines(d / "y.memh"), w = lines(d / "stage_w.memh");
  ASSERT_EQ(nx.size(), nd + 300);
  ASSERT_EQ(y.size(), nd + 300);
  for (std::size_t i = 0; i < 300; ++i) {
    const std::size_t row = nd + i;
    const auto v = lobefx::cosim::random_vector(*model, 9, i);
    const auto c = csv_row(csv[row + 1]);
    ASSERT_GE(c.size(), 11u);
    EXPECT_EQ(c[0], static_cast<long long>(row));
    for (int k = 0; k < 6; ++k) EXPECT_EQ(c[1 + k], v.in[static_cast<std::size_t>(k)]) << "vector " << i;
    EXPECT_EQ(c[7], v.material);
    const auto o = model->eval(v.in, v.material, v.n);
    EXPECT_EQ(c[9], o.y);
    EXPECT_EQ(c[10], o.out);
    // $readmemh: 4-bit two's complement for nx, y in Y_W bits, stages in 64.
    EXPECT_EQ(std::stoll(nx[row], nullptr, 16), v.in[0] & 0xf) << nx[row];
    EXPECT_EQ(std::stoll(y[row], nullptr, 16), o.y);
    EXPECT_EQ(std::stoull(w[row], nullptr, 16), static_cast<unsigned long long>(model->trace(v.in, v.material, v.n).w));
  }
  // Vector i depends on (seed, i) only: a shorter run is the same start.
  const fs::path d2 = d.string() + "_short";
  ASSERT_EQ(run({"vectors", "--config", "narrow", "--count", "50", "--seed", "9", "--out", d2.string()}).code, 0);
  const auto nx2 = lines(d2 / "nx.memh");
  ASSERT_EQ(nx2.size(), 50u);
  for (std::size_t i = 0; i < 50; ++i) EXPECT_EQ(nx2[i], nx[nd + i]) << i;
}

TEST(CliVectors, BadInput) {
  const Result zero = run({"vectors", "--config", "narrow", "--count", "0", "--out", "/tmp/x"});
  EXPECT_NE(zero.code, 0);
  EXPECT_NE(zero.err.find("lobefx vectors: --count = 0 is out of range"), std::string::npos) << zero.err;
  const Result file = run({"vectors", "--config", "narrow", "--out", "/dev/null"});
  EXPECT_NE(file.code, 0);
  EXPECT_NE(file.err.find("/dev/null exists and is not a directory"), std::string::npos) << file.err;
  const Result both = run({"vectors", "x.toml", "--config", "narrow", "--out", "/tmp/x"});
  EXPECT_EQ(both.code, 1);
  EXPECT_NE(both.err.find("give a scene or --config, not both"), std::string::npos) << both.err;
  EXPECT_NE(run({"vectors", "--config", "narrow"}).code, 0);  // --out is required
}

}  // namespace
