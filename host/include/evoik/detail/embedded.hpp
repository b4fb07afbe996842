#pragma once
#include <string>
#include <vector>

namespace evoik::detail {
struct EmbeddedFile {
  std::string name;
  std::string contents;
};
}  // namespace evoik::detail
