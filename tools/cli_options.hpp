#pragma once
// Command-line options of `convect`.
#include <optional>
#include <stdexcept>
#include <string>

#include "shared_flags.hpp"

namespace convect::tools {

struct CliOptions : SharedFlags {
  std::string input;
  std::string output;
  std::string stats_path;
  bool stream = false;
  bool evict = false;
  bool refine = true;  // --no-refinement clears it (to measure what refinement buys)
  bool face_scaffolding = true;  // --no-face-scaffolding clears it (to measure what it buys)
  bool plug_tunnels = false;
  bool huge_pages = true;  // --no-huge-pages clears it
  bool quiet = false;
  bool help = false;
  bool version = false;
};
/// Parses argv. Throws UsageError.
CliOptions parse_cli(int argc, char** argv);

/// The text of `convect --help`.
std::string help_text();

}  // namespace convect::tools
