#pragma once
// The two keys every JSON output carries, "format" ("rotpatch.<name>") and "format_version"
// ("MAJOR.MINOR"), and the check a reader makes of them (docs/formats.md, "Versions"). A new key
// is a minor bump; a removed or changed key is a major one. Readers accept files without the keys
// (older outputs) and files of the same major with any minor.

#include <optional>
#include <string>
#include <string_view>

#include "geometry/core/status.h"

namespace rotpatch {

/// The version this build writes of a format, each format on its own: bump `minor` in the
/// table of json_format.cpp when a key is added, `major` (and minor 0) when one is removed or
/// changed.
struct FormatVersion {
  int major = 1;
  int minor = 0;
};

/// The version of format `name` (report, layout, patches, config, parts, model, schedule,
/// checks); throws std::logic_error for another name.
FormatVersion formatVersionOf(std::string_view name);

/// "rotpatch.<name>", e.g. formatName("parts") == "rotpatch.parts".
std::string formatName(std::string_view name);

/// "MAJOR.MINOR" of what this build writes of format `name`, e.g. "1.0".
std::string formatVersion(std::string_view name);

/// The check of the two keys as read from FILE (`file` names it in messages); a key absent is
/// std::nullopt, a key that is not a string is given as `notString`. Errors (invalidInput, one
/// line): "FILE: format_version 2.0 is newer than this rotpatch reads (1.x)", "FILE: format is
/// rotpatch.parts, expected rotpatch.patches", "FILE: format_version x is not MAJOR.MINOR".
Status checkFormatKeys(const std::optional<std::string>& format,
                       const std::optional<std::string>& version, std::string_view name,
                       const std::string& file);

/// Sets j["format"] and j["format_version"] (j an object of nlohmann::json or ordered_json; call
/// it first so that the two keys lead an ordered_json).
template <class Json>
void stampFormat(Json& j, std::string_view name) {
  j["format"] = formatName(name);
  j["format_version"] = formatVersion(name);
}

/// checkFormatKeys on a parsed document j (anything but an object passes: the reader's own
/// checks then name what is wrong).
template <class Json>
Status checkFormat(const Json& j, std::string_view name, const std::string& file) {
  if (!j.is_object()) return Status::ok();
  auto key = [&](const char* k) -> std::optional<std::string> {
    auto it = j.find(k);
    if (it == j.end()) return std::nullopt;
    if (!it->is_string()) return std::string(1, '\0');  // not a string: refused below
    return it->template get<std::string>();
  };
  return checkFormatKeys(key("format"), key("format_version"), name, file);
}

}  // namespace rotpatch
