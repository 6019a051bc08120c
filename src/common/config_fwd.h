// Forward declarations of common/binding.h and common/config.h, for headers that name a
// layout's description without needing its definition.
#pragma once

namespace roughvib::config {
struct ObjectSpec;
template <typename T>
class Binding;
template <typename E>
class EnumNames;
}  // namespace roughvib::config
