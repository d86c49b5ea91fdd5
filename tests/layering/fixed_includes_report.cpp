// Must not compile: core/fixed sits below core/report, so a report header is
// not on its include path (tests/CMakeLists.txt builds this and expects the
// compiler to say so).
#include "error_runtime.hpp"
