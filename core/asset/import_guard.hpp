#pragma once
// Assimp on an untrusted file, first in a child process: a file built to make
// a loader reserve hundreds of gigabytes or loop (Assimp's own invalid/
// models hold such) stops the child, under an address-space limit
// (AssetLimits::kImportMemoryBytes beyond what the process holds) and a CPU
// limit, and never the caller.
#include <string>

namespace lobefx {

// "" when Assimp reads `path` with post-processing `flags` within the
// limits; else why not (Assimp's message, or the limit that stopped it).
std::string trial_import(const std::string& path, unsigned flags);

}  // namespace lobefx
