// Skeleton-stream CSV, version 1 (DESIGN.md, "Formats"; shared/data/README.md): reading and
// writing tracked joint positions.
#pragma once

#include <string>
#include <string_view>

#include "base/result.h"
#include "motion/skeleton_stream.h"

namespace vt::motion {

// Parses skeleton-stream CSV text. Rules: the first line is `# format: skeleton-stream-csv 1`;
// further `#` lines are comments (`# key: value` ones are kept as metadata) and may only come
// before the header; the header is `t` followed by `<Joint>.x,<Joint>.y,<Joint>.z` triplets with
// distinct joint names; each row has exactly the header's field count; `t` and positions are
// finite decimal numbers, `t` strictly increasing; a joint's three fields are either all numbers
// or all empty (not tracked). CRLF line ends are accepted. Errors give `file`, the 1-based line
// and the reason; nothing is returned from a partially read file.
Result<SkeletonStream> ParseSkeletonStreamCsv(std::string_view text, std::string_view file);
// Reads and parses the file at `path`.
Result<SkeletonStream> ReadSkeletonStreamCsvFile(const std::string& path);

// Formats `stream` as skeleton-stream CSV: the format line, its metadata as `# key: value`
// lines, the header, then one row per frame (t with 3 decimals, positions with 4; untracked
// joints as three empty fields).
std::string FormatSkeletonStreamCsv(const SkeletonStream& stream);
// Writes FormatSkeletonStreamCsv(stream) to `path`; the error names the path.
Status WriteSkeletonStreamCsvFile(const std::string& path, const SkeletonStream& stream);

}  // namespace vt::motion
