// vdem — library version, set by CMake.
#pragma once

namespace vdem {
[[nodiscard]] const char* version() noexcept;
}
