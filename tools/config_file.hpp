// Every gentrack_config parameter settable by name, from a file or a string.
//
// File format, one setting per line:
//
//     # comment ('#' or ';' starts a comment, also after a value)
//     max_targets = 64
//     cost_ceiling = 0.4
//     entrance0 = 0, 400, 50, 680      # x, y, w, h in pixels
//
// Keys are the gentrack_config field names, exactly (case matters). u32 and u64 values are
// decimal or 0x-hexadecimal, f32 values decimal with '.' whatever the
// locale. entrance0..entrance3 set entrances[K] and raise n_entrances to at
// least K + 1; an explicit n_entrances line sets it outright. A repeated key
// keeps its last value. The keys and their descriptions live in one table,
// config_fields(). gentrack 0.1's keys are still read for one version
// (eps_x as box_noise, lambda_D as pair_radius, ...); its frame counts and
// per-frame speeds (max_coast, max_age, vmax, tau_v) convert at the frame
// rate in effect at that line: max_coast_s = max_coast / frame_rate.
#ifndef GENTRACK_TOOLS_CONFIG_FILE_HPP
#define GENTRACK_TOOLS_CONFIG_FILE_HPP

#include <cstddef>
#include <string>
#include <vector>

#include "gentrack/gentrack.h"
#include "mot_io.hpp" // ToolError

namespace gtk {

enum class FieldType { U32, F32, U64, RECT };

struct ConfigField {
    const char *name;        // key, = the gentrack_config field name (entranceK for entrances[K])
    FieldType type;
    std::size_t offset;      // byte offset inside gentrack_config
    const char *description; // one line
};

// Every field of gentrack_config, in the order format_config() prints them
// (the struct's order, except that n_entrances follows the entrance keys so
// that reading the output back restores it).
const std::vector<ConfigField> &config_fields();

// Applies a config file on top of cfg, then validates the result. Throws
// ToolError "path:line: ..." for a line that is not 'key = value', an unknown
// key (the message lists every valid key), or a bad value (not a number,
// negative or beyond 2^32-1 for a u32, not finite for an f32, trailing junk);
// "path: <gentrack_strerror>" when the result fails gentrack_config_validate
// (only with validate = true: a caller that combines the file with settings
// from elsewhere validates once, after the last, and can name the origin);
// "path: ..." when the file cannot be read. On any error cfg is unchanged.
void apply_config_file(const std::string &path, gentrack_config &cfg, bool validate = true);

// One setting, e.g. from a command-line "--set key=value". Same key and value
// checks as a file line, with messages "origin: ..."; cfg is unchanged on
// error. It does NOT validate the whole configuration, so several settings
// can pass through invalid combinations (noise_share then velocity_share); call
// check_config() once after the last one.
void apply_config_string(const std::string &key, const std::string &value, gentrack_config &cfg,
                         const std::string &origin = "--set");

// Throws ToolError "origin: <gentrack_strerror>" unless cfg is valid.
void check_config(const gentrack_config &cfg, const std::string &origin);

// The whole configuration as a config file: one 'key = value  # description'
// line per field. apply_config_file() on the output reproduces cfg exactly,
// bit for bit (floats are printed in the shortest form that reads back to the
// same float, e.g. 0.05 rather than 0.0500000007).
std::string format_config(const gentrack_config &cfg);

// "auto", "clustered", "region" or "global" to a gentrack_assoc_mode; throws
// ToolError listing the valid names for anything else.
uint32_t parse_assoc_mode(const std::string &name);

} // namespace gtk

#endif
