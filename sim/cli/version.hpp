#pragma once
// `lobefx --version`: this build's version and git revision, and the version
// of each external tool as found on PATH now (the tools a run would use).
#include <string>

namespace lobefx::cli {

std::string version_text();

}  // namespace lobefx::cli
