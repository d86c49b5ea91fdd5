// Must not compile: core/asset sits below core/frame, so a frame header is
// not on its include path (tests/CMakeLists.txt builds this and expects the
// compiler to say so).
#include "frame_build.hpp"
