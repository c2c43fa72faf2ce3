#include "common/paths.h"

#include <cstdlib>

namespace declutter {
namespace build_info {
extern const char* const kRevision;  // generated: build/generated/build_info.cc
}  // namespace build_info

std::string DataRoot() {
  const char* env = std::getenv("DECLUTTER_DATA_DIR");
  if (env && *env) return env;
  return DECLUTTER_SOURCE_DIR;
}

std::string DataPath(const std::string& relative) { return DataRoot() + "/" + relative; }

std::string BuildRevision() { return build_info::kRevision; }

}  // namespace declutter
