#include "common/paths.h"

#include <cstdlib>

namespace declutter {

std::string DataRoot() {
  const char* env = std::getenv("DECLUTTER_DATA_DIR");
  if (env && *env) return env;
  return DECLUTTER_SOURCE_DIR;
}

std::string DataPath(const std::string& relative) { return DataRoot() + "/" + relative; }

std::string BuildRevision() { return DECLUTTER_GIT_REVISION; }

}  // namespace declutter
