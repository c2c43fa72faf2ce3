#pragma once
/// @file
/// Where declutter finds its data files (models/, scenes/, planning/domains/).

#include <string>

namespace declutter {

/// The project's data root: `$DECLUTTER_DATA_DIR` if set, else the source tree the binary was built
/// from. Files are addressed relative to it, e.g. `DataPath("models/gripper.json")`.
std::string DataRoot();
/// `DataRoot() + "/" + relative`.
std::string DataPath(const std::string& relative);
/// The git revision the binary was built from (`git describe --always --dirty`), or "unknown".
std::string BuildRevision();

}  // namespace declutter
