// gentrack_config by name: the field table, config files and --set strings.
#include "config_file.hpp"
#include "text.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <iterator>
#include <string_view>
#include <system_error>

namespace gtk {
namespace {

// The table's type must be the field's: a float field read as U32 would
// round-trip its bits and look right.
template <typename T> constexpr FieldType type_of();
template <> constexpr FieldType type_of<uint32_t>() { return FieldType::U32; }
template <> constexpr FieldType type_of<uint64_t>() { return FieldType::U64; }
template <> constexpr FieldType type_of<float>() { return FieldType::F32; }
template <FieldType Declared, typename T> constexpr FieldType checked_type()
{
    static_assert(type_of<T>() == Declared, "GTK_FIELD type differs from the gentrack_config field's");
    return Declared;
}

#define GTK_FIELD(type, field, desc)                                                                         \
    ConfigField{#field, checked_type<FieldType::type, decltype(gentrack_config::field)>(),                  \
                offsetof(gentrack_config, field), desc}
#define GTK_ENTRANCE(k)                                                                                      \
    ConfigField{"entrance" #k, FieldType::RECT,                                                             \
                offsetof(gentrack_config, entrances) + (k) * sizeof(gentrack_rect),                          \
                "entrance area " #k ": x,y,w,h pixels; entrance_penalty applies inside"}

// THE table: every field of gentrack_config, once.
constexpr ConfigField kFields[] = {
    // capacities: they fix the arena size
    GTK_FIELD(U32, max_targets, "live tracks at once (k)"),
    GTK_FIELD(U32, max_detections, "detections per frame (D); more are dropped by lowest confidence"),
    GTK_FIELD(U32, particles, "particles per target (S)"),
    GTK_FIELD(U32, pso_iterations, "PSO iterations per frame (0 disables PSO refinement)"),
    GTK_FIELD(U32, history_len, "past states kept per track for velocity regression (H)"),
    GTK_FIELD(U32, regression_window, "frames used by the velocity regression (F, 0 < F <= H)"),
    GTK_FIELD(U32, descriptor_len, "appearance descriptor floats per box (0: motion only)"),
    GTK_FIELD(U32, image_width, "largest image width the tracker sees (I_w), pixels"),
    GTK_FIELD(U32, image_height, "largest image height the tracker sees (I_h), pixels"),
    GTK_FIELD(U32, grid_cell, "occupancy grid cell size g_x = g_y, pixels (eq.11)"),
    GTK_FIELD(U32, solver_capacity, "largest tracks-or-detections side of one assignment problem"),
    GTK_FIELD(F32, weak_max_age_s, "d_max (eq.7, eq.10), seconds: weak-track age limit; not SORT's max_age (max_coast_s)"),
    GTK_FIELD(U32, confirm_hits, "matches before a track is reported (tentative stage)"),
    GTK_FIELD(U32, assoc_mode, "association: 0 global, 1 clustered, 2 region, 3 auto"),
    GTK_FIELD(U32, region_cols, "region mode (and auto's split): columns of the image split"),
    GTK_FIELD(U32, region_rows, "region mode (and auto's split): rows of the image split"),
    GTK_FIELD(U32, shared_top_n, "shared detections: tracks compared per cluster (0: all valid)"),
    // time and motion (beyond the paper)
    GTK_FIELD(F32, frame_rate, "nominal frames per second; the *_s durations are seconds"),
    GTK_FIELD(F32, max_coast_s, "a weak track is removed after coasting this many seconds"),
    GTK_FIELD(F32, report_coast_s, "a confirmed weak track is still reported while it has coasted at most this long"),
    GTK_FIELD(U32, velocity_model, "velocity: 0 alpha-beta filter, 1 the paper's regression"),
    GTK_FIELD(U32, coast_model, "weak tracks move: 0 by their velocity, 1 by the paper's eq.8-9"),
    GTK_FIELD(F32, filter_gain_x, "velocity filter alpha: share of the innovation the box takes, (0,1]"),
    GTK_FIELD(F32, filter_gain_v, "velocity filter beta: share the centre velocity takes, [0,1]"),
    GTK_FIELD(U32, camera_estimate, "camera motion from the boxes when none is given: 0 off, 1 shift and scale"),
    GTK_FIELD(F32, camera_search, "largest camera shift per step the estimate looks for, in mean box heights, (0,10]"),
    GTK_FIELD(F32, camera_min_shift, "an estimate is applied when it moves the tracks by at least this, mean box heights, [0,1]"),
    // eq.1: random motion model
    GTK_FIELD(F32, box_noise, "epsilon_X (eq.1): gain of the random box perturbation, [0,10]"),
    GTK_FIELD(F32, velocity_noise, "epsilon_V (eq.1): gain of the random velocity perturbation, [0,10]"),
    GTK_FIELD(F32, noise_share, "lambda_X (eq.1): share of a particle's step that is noise; + velocity_share = 1"),
    GTK_FIELD(F32, velocity_share, "lambda_V (eq.1): share of a particle's step that follows its velocity"),
    GTK_FIELD(F32, box_noise_bound, "U_X^max (eq.1) as a fraction of the previous box size, [0,10]"),
    GTK_FIELD(F32, velocity_noise_bound, "U_V^max (eq.1) as a fraction of the previous box size, [0,10]"),
    GTK_FIELD(F32, max_speed, "V^max (eq.1): velocity bound, box sizes per second, [0,1000]"),
    GTK_FIELD(F32, coast_spread, "eq.1 U^max grows by this fraction per second a track has coasted"),
    // eq.2-4: PSO fitness
    GTK_FIELD(F32, fitness_history_weight, "sigma_h (eq.2): fitness against the previous optimal state; the three sum to 1"),
    GTK_FIELD(F32, fitness_personal_weight, "sigma_p (eq.2): fitness against the particle's previous PSO update"),
    GTK_FIELD(F32, fitness_social_weight, "sigma_i (eq.2): social fitness, away from neighbours (eq.4)"),
    GTK_FIELD(F32, fitness_appearance_weight, "lambda_s (eq.3): appearance share of f (0 without descriptors); + fitness_motion_weight = 1"),
    GTK_FIELD(F32, fitness_motion_weight, "lambda_m (eq.3): motion share of f"),
    GTK_FIELD(F32, fitness_motion_range, "d_{o,m} (eq.3) as a multiple of the target's box diagonal, (0,100]"),
    GTK_FIELD(F32, social_position_weight, "xi_p (eq.4): position share of the social fitness; + social_velocity_weight = 1"),
    GTK_FIELD(F32, social_velocity_weight, "xi_V (eq.4): velocity share of the social fitness"),
    GTK_FIELD(F32, neighbour_radius, "epsilon_nei (eq.4) as a multiple of the target's box diagonal, (0,100]"),
    GTK_FIELD(F32, pso_cognitive, "PSO c1, cognitive coefficient, [0,10]; c1 + c2 > 4 (Clerc-Kennedy)"),
    GTK_FIELD(F32, pso_social, "PSO c2, social coefficient, [0,10]"),
    // eq.5-6: matching cost
    GTK_FIELD(F32, cost_motion_weight, "lambda_p (eq.5): weight of the particles' motion cost; the three sum to 1"),
    GTK_FIELD(F32, cost_confidence_weight, "lambda_d (eq.5): weight of 1 - detection confidence"),
    GTK_FIELD(F32, cost_penalty_weight, "lambda_h (eq.5): weight of the track's penalty"),
    GTK_FIELD(F32, cost_iou_weight, "sigma_u (eq.6): IoU share of the motion cost; + cost_distance_weight = 1"),
    GTK_FIELD(F32, cost_distance_weight, "sigma_d (eq.6): centre-distance share of the motion cost"),
    GTK_FIELD(F32, iou_height_weight, "eq.6 weight of the height-interval IoU against 2-D IoU, in [0,1]"),
    GTK_FIELD(F32, cost_ceiling, "pairs costing more stay unmatched, in (0,1]"),
    // eq.7-9: weak tracks
    GTK_FIELD(F32, recovery_threshold, "rho_re (eq.7): global-best fitness above which a weak track recovers, [0,1]"),
    GTK_FIELD(F32, penalty_onset, "eta (eq.7): sigma = eta x d_max; the larger, the later the penalty grows, (1,1000]"),
    GTK_FIELD(F32, entrance_penalty, "eq.7 Delta_e inside entrance areas, in [0,1]"),
    GTK_FIELD(F32, neighbour_follow_cosine, "delta_d (eq.8): velocity cosine above which a weak track follows its neighbours, [-1,1]"),
    GTK_FIELD(F32, global_best_trust, "sigma_g (eq.8): share of the PSO global best in a weak track's box, [0,1]"),
    GTK_FIELD(F32, coast_min_speed, "tau_V (eq.9): weak tracks slower than this stay put, pixels per second"),
    // eq.11-12: association
    GTK_FIELD(F32, grid_inflate, "eq.11 epsilon: box inflation ratio on the grid, in [0,4]"),
    GTK_FIELD(F32, pair_radius, "lambda_D (eq.12): valid-pair radius as a multiple of the detection diagonal, (1,100]"),
    GTK_FIELD(F32, size_gate, "eq.12 valid pair only if the heights differ by at most this ratio (0: off)"),
    GTK_FIELD(F32, min_match_iou, "a track matched last frame pairs only with detections overlapping its prediction by this IoU (0: off)"),
    // lifecycle
    GTK_FIELD(F32, birth_confidence, "unmatched detections below this confidence do not start tracks"),
    GTK_FIELD(F32, score_scale, "confidence = clamp(score / score_scale, 0, 1); 0: auto (probabilities as they are, other scales by their running score_quantile)"),
    GTK_FIELD(F32, score_quantile, "score_scale 0: the quantile of a non-probability detector's scores that counts as certain, (0,1]"),
    GTK_FIELD(F32, score_floor, "score_scale 0, scores not probabilities: the confidence of a score of 0, [0,1)"),
    GTK_FIELD(F32, report_penalty, "weak tracks are reported while penalty < this (0: never)"),
    // appearance where identity is decided (beyond the paper)
    GTK_FIELD(F32, appearance_weight, "lambda_a: weight of the appearance distance in the matching cost"),
    GTK_FIELD(F32, appearance_distance, "cosine distance at which the appearance cost saturates, (0,2]"),
    GTK_FIELD(F32, appearance_rate, "share a matched descriptor takes in the track's reference, (0,1]"),
    GTK_FIELD(F32, reid_s, "seconds a track lost past max_coast_s can still be re-identified (0: never)"),
    GTK_FIELD(F32, reid_similarity, "cosine similarity a detection needs to re-identify a lost track"),
    GTK_FIELD(F32, reid_radius, "re-identification radius: detection diagonals x (1 + seconds lost)"),
    // identity
    GTK_FIELD(U32, match_across_classes, "1: detections of any class may match a track (0: its own class only)"),
    GTK_FIELD(U32, group_min_tracks, "clusters of at least this many tracks are groups with stable ids (0: none)"),
    GTK_FIELD(U32, id_base, "first track id (>= 1)"),
    GTK_FIELD(U32, id_stride, "ids go id_base, id_base + id_stride, ... (>= 1; several cameras: base k, stride n)"),
    // entrances: n_entrances comes after the entrance keys (each raises it)
    GTK_ENTRANCE(0),
    GTK_ENTRANCE(1),
    GTK_ENTRANCE(2),
    GTK_ENTRANCE(3),
    GTK_FIELD(U32, n_entrances, "entrance areas in use; set after the entranceK lines, so it wins"),
    GTK_FIELD(U64, seed, "PRNG seed: same seed and input give bit-identical output"),
};

#undef GTK_FIELD
#undef GTK_ENTRANCE

static_assert(GENTRACK_MAX_ENTRANCES == 4, "the table has entrance0..entrance3");

constexpr std::size_t field_size(FieldType t)
{
    return t == FieldType::U32 ? 4 : t == FieldType::F32 ? 4 : t == FieldType::U64 ? 8 : sizeof(gentrack_rect);
}

// The table covers gentrack_config exactly: no two entries overlap and their
// sizes add up to the struct's size, so a field added to the struct without a
// table entry (or a typo'd offset) fails to compile. struct_size is the one
// field a file does not set (gentrack_config_default does).
static_assert(offsetof(gentrack_config, struct_size) == 0, "struct_size comes first");
constexpr bool is_unlisted(std::size_t offset)
{
    return offset < sizeof(uint32_t);
}
constexpr bool table_covers_config()
{
    std::size_t total = sizeof(uint32_t); // struct_size
    for (const ConfigField &a : kFields) {
        if (is_unlisted(a.offset) || a.offset + field_size(a.type) > sizeof(gentrack_config))
            return false;
        for (const ConfigField &b : kFields)
            if (&a != &b && a.offset < b.offset + field_size(b.type) && b.offset < a.offset + field_size(a.type))
                return false;
        total += field_size(a.type);
    }
    return total == sizeof(gentrack_config);
}
static_assert(table_covers_config(), "gentrack_config changed: update the table in config_file.cpp");



// The value check returns an empty string on success, or the reason.
std::string parse_unsigned(std::string_view s, uint64_t max, uint64_t &out)
{
    const std::string_view orig = s;
    if (s.empty())
        return "missing value (expected an unsigned integer)";
    if (s[0] == '-')
        return quote(orig, 60) + " is negative (expected an unsigned integer)";
    if (s[0] == '+')
        s.remove_prefix(1);
    int base = 10;
    if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
        s.remove_prefix(2);
        base = 16;
    }
    uint64_t v = 0;
    const char *end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, v, base);
    if (s.empty() || r.ptr == s.data())
        return quote(orig, 60) + " is not an unsigned integer";
    if (r.ec == std::errc::result_out_of_range || (r.ec == std::errc() && r.ptr == end && v > max))
        return quote(orig, 60) + " is out of range (at most " + std::to_string(max) + ")";
    if (r.ec != std::errc() || r.ptr != end)
        return quote(orig, 60) + " is not an unsigned integer (trailing characters)";
    out = v;
    return {};
}

std::string parse_float(std::string_view s, float &out)
{
    const std::string_view orig = s;
    if (s.empty())
        return "missing value (expected a number)";
    if (s[0] == '+') {
        s.remove_prefix(1);
        if (s.empty() || s[0] == '+' || s[0] == '-')
            return quote(orig, 60) + " is not a number";
    }
    float v = 0.0f;
    const char *end = s.data() + s.size();
    const auto r = std::from_chars(s.data(), end, v, std::chars_format::general);
    if (r.ec == std::errc::invalid_argument || r.ptr == s.data())
        return quote(orig, 60) + " is not a number";
    if (r.ptr != end)
        return quote(orig, 60) + " is not a number (trailing characters)";
    if (r.ec == std::errc::result_out_of_range)
        return quote(orig, 60) + " is out of the float range";
    if (!std::isfinite(v))
        return quote(orig, 60) + " is not finite";
    out = v;
    return {};
}

std::string parse_rect(std::string_view s, gentrack_rect &out)
{
    float v[4];
    std::size_t n = 0, start = 0;
    for (;;) {
        const std::size_t comma = s.find(',', start);
        const std::string_view part =
            trim(s.substr(start, comma == std::string_view::npos ? comma : comma - start));
        if (n < 4) {
            std::string err = parse_float(part, v[n]);
            if (!err.empty())
                return "component " + std::to_string(n + 1) + ": " + err;
        }
        n++;
        if (comma == std::string_view::npos)
            break;
        start = comma + 1;
    }
    if (n != 4)
        return quote(s, 60) + " has " + std::to_string(n) + " numbers (expected x,y,w,h)";
    out = gentrack_rect{v[0], v[1], v[2], v[3]};
    return {};
}

std::string valid_keys()
{
    std::string s;
    for (const ConfigField &f : kFields) {
        if (!s.empty())
            s += ", ";
        s += f.name;
    }
    return s;
}

bool same_ignoring_case(std::string_view a, std::string_view b)
{
    if (a.size() != b.size())
        return false;
    for (std::size_t i = 0; i < a.size(); i++) {
        const char x = static_cast<char>(a[i] >= 'A' && a[i] <= 'Z' ? a[i] - 'A' + 'a' : a[i]);
        const char y = static_cast<char>(b[i] >= 'A' && b[i] <= 'Z' ? b[i] - 'A' + 'a' : b[i]);
        if (x != y)
            return false;
    }
    return true;
}

// gentrack 0.1's keys, read for one version. 0.1 named most weights by the
// paper's symbol (eps_x, lambda_d next to lambda_D) and counted durations in
// frames and speeds per frame; 0.2 names fields for what they do and counts
// seconds. A 0.1 key in frames or per frame converts at the frame rate in
// effect when its line is read.
enum class LegacyUnit { SAME, FRAMES_TO_SECONDS, PER_FRAME_TO_PER_SECOND };
struct LegacyKey {
    const char *old_name;
    const char *new_name;
    LegacyUnit unit;
};
constexpr LegacyKey kLegacyKeys[] = {
    {"max_coast", "max_coast_s", LegacyUnit::FRAMES_TO_SECONDS},
    {"max_age", "weak_max_age_s", LegacyUnit::FRAMES_TO_SECONDS},
    {"vmax", "max_speed", LegacyUnit::PER_FRAME_TO_PER_SECOND},
    {"tau_v", "coast_min_speed", LegacyUnit::PER_FRAME_TO_PER_SECOND},
    {"eps_x", "box_noise", LegacyUnit::SAME},
    {"eps_v", "velocity_noise", LegacyUnit::SAME},
    {"lambda_x", "noise_share", LegacyUnit::SAME},
    {"lambda_v", "velocity_share", LegacyUnit::SAME},
    {"umax_x", "box_noise_bound", LegacyUnit::SAME},
    {"umax_v", "velocity_noise_bound", LegacyUnit::SAME},
    {"sigma_h", "fitness_history_weight", LegacyUnit::SAME},
    {"sigma_p", "fitness_personal_weight", LegacyUnit::SAME},
    {"sigma_i", "fitness_social_weight", LegacyUnit::SAME},
    {"lambda_s", "fitness_appearance_weight", LegacyUnit::SAME},
    {"lambda_m", "fitness_motion_weight", LegacyUnit::SAME},
    {"motion_norm", "fitness_motion_range", LegacyUnit::SAME},
    {"xi_p", "social_position_weight", LegacyUnit::SAME},
    {"xi_v", "social_velocity_weight", LegacyUnit::SAME},
    {"nei_radius", "neighbour_radius", LegacyUnit::SAME},
    {"pso_c1", "pso_cognitive", LegacyUnit::SAME},
    {"pso_c2", "pso_social", LegacyUnit::SAME},
    {"lambda_p", "cost_motion_weight", LegacyUnit::SAME},
    {"lambda_d", "cost_confidence_weight", LegacyUnit::SAME},
    {"lambda_h", "cost_penalty_weight", LegacyUnit::SAME},
    {"sigma_u", "cost_iou_weight", LegacyUnit::SAME},
    {"sigma_d", "cost_distance_weight", LegacyUnit::SAME},
    {"rho_re", "recovery_threshold", LegacyUnit::SAME},
    {"eta", "penalty_onset", LegacyUnit::SAME},
    {"delta_d", "neighbour_follow_cosine", LegacyUnit::SAME},
    {"sigma_g", "global_best_trust", LegacyUnit::SAME},
    {"lambda_D", "pair_radius", LegacyUnit::SAME},
};

const ConfigField *find_field(std::string_view key)
{
    for (const ConfigField &f : kFields)
        if (key == f.name)
            return &f;
    return nullptr;
}

const LegacyKey *legacy_key(std::string_view key)
{
    for (const LegacyKey &k : kLegacyKeys)
        if (key == k.old_name)
            return &k;
    return nullptr;
}

void set_field_by_name(std::string_view key, std::string_view value, gentrack_config &cfg,
                       const std::string &prefix);

// A 0.1 key: the value, converted, goes to its 0.2 field.
void set_legacy_field(const LegacyKey &k, std::string_view value, gentrack_config &cfg, const std::string &prefix)
{
    if (k.unit == LegacyUnit::SAME) {
        set_field_by_name(k.new_name, value, cfg, prefix);
        return;
    }
    float v = 0.0f;
    const bool frames = k.unit == LegacyUnit::FRAMES_TO_SECONDS;
    if (frames) {
        uint64_t n = 0;
        const std::string err = parse_unsigned(value, UINT32_MAX, n);
        if (!err.empty())
            throw ToolError(prefix + "bad value for " + k.old_name + ": " + err);
        v = static_cast<float>(n) / cfg.frame_rate;
    } else {
        const std::string err = parse_float(value, v);
        if (!err.empty())
            throw ToolError(prefix + "bad value for " + k.old_name + ": " + err);
        v *= cfg.frame_rate;
    }
    // an f32 that is not finite is a bad value, converted or not (30 frames
    // at frame_rate = 0 are inf seconds; 0 frames NaN)
    if (!std::isfinite(v)) {
        char rate[32];
        const auto r = std::to_chars(rate, rate + sizeof rate, cfg.frame_rate);
        throw ToolError(prefix + "bad value for " + k.old_name + ": " + quote(value, 60) +
                        (frames ? " frames" : " per frame") + " at frame_rate = " +
                        std::string(rate, static_cast<std::size_t>(r.ptr - rate)) + " is not a finite " +
                        k.new_name);
    }
    const ConfigField *f = find_field(k.new_name);
    std::memcpy(reinterpret_cast<unsigned char *>(&cfg) + f->offset, &v, sizeof v);
}

// Sets one field of cfg; prefix is "path:line: " or "origin: ".
void set_field(std::string_view key, std::string_view value, gentrack_config &cfg, const std::string &prefix)
{
    if (const LegacyKey *k = legacy_key(key)) {
        set_legacy_field(*k, value, cfg, prefix);
        return;
    }
    set_field_by_name(key, value, cfg, prefix);
}

void set_field_by_name(std::string_view key, std::string_view value, gentrack_config &cfg,
                       const std::string &prefix)
{
    const ConfigField *field = find_field(key);
    if (!field) {
        std::string msg = prefix + "unknown key " + quote(key, 60);
        for (const ConfigField &f : kFields)
            if (same_ignoring_case(key, f.name)) {
                msg += std::string("; did you mean '") + f.name + "'?";
                break;
            }
        throw ToolError(msg + "; valid keys: " + valid_keys());
    }
    unsigned char *base = reinterpret_cast<unsigned char *>(&cfg) + field->offset;
    std::string err;
    switch (field->type) {
    case FieldType::U32: {
        uint64_t v = 0;
        err = parse_unsigned(value, UINT32_MAX, v);
        if (err.empty()) {
            const uint32_t u = static_cast<uint32_t>(v);
            std::memcpy(base, &u, sizeof u);
        }
        break;
    }
    case FieldType::U64: {
        uint64_t v = 0;
        err = parse_unsigned(value, UINT64_MAX, v);
        if (err.empty())
            std::memcpy(base, &v, sizeof v);
        break;
    }
    case FieldType::F32: {
        float v = 0.0f;
        err = parse_float(value, v);
        if (err.empty())
            std::memcpy(base, &v, sizeof v);
        break;
    }
    case FieldType::RECT: {
        gentrack_rect r{};
        err = parse_rect(value, r);
        if (err.empty()) {
            std::memcpy(base, &r, sizeof r);
            const uint32_t k =
                static_cast<uint32_t>((field->offset - offsetof(gentrack_config, entrances)) / sizeof(gentrack_rect));
            cfg.n_entrances = std::max(cfg.n_entrances, k + 1);
        }
        break;
    }
    }
    if (!err.empty())
        throw ToolError(prefix + "bad value for " + field->name + ": " + err);
}

std::string format_value(const gentrack_config &cfg, const ConfigField &f)
{
    const unsigned char *base = reinterpret_cast<const unsigned char *>(&cfg) + f.offset;
    char buf[128];
    char *p = buf;
    char *const end = buf + sizeof buf;
    auto put_float = [&](float v) { p = std::to_chars(p, end, v).ptr; }; // shortest exact form
    switch (f.type) {
    case FieldType::U32: {
        uint32_t v;
        std::memcpy(&v, base, sizeof v);
        p = std::to_chars(p, end, v).ptr;
        break;
    }
    case FieldType::U64: {
        uint64_t v;
        std::memcpy(&v, base, sizeof v);
        p = std::to_chars(p, end, v).ptr;
        break;
    }
    case FieldType::F32: {
        float v;
        std::memcpy(&v, base, sizeof v);
        put_float(v);
        break;
    }
    case FieldType::RECT: {
        gentrack_rect r;
        std::memcpy(&r, base, sizeof r);
        const float parts[4] = {r.x, r.y, r.w, r.h};
        for (int i = 0; i < 4; i++) {
            if (i)
                *p++ = ',';
            put_float(parts[i]);
        }
        break;
    }
    }
    return std::string(buf, static_cast<std::size_t>(p - buf));
}

} // namespace

const std::vector<ConfigField> &config_fields()
{
    static const std::vector<ConfigField> fields(std::begin(kFields), std::end(kFields));
    return fields;
}

void check_config(const gentrack_config &cfg, const std::string &origin)
{
    const gentrack_status st = gentrack_config_validate(&cfg);
    if (st != GENTRACK_OK)
        throw ToolError(origin + ": " + gentrack_strerror(st));
}

void apply_config_string(const std::string &key, const std::string &value, gentrack_config &cfg,
                         const std::string &origin)
{
    gentrack_config next = cfg;
    set_field(trim(key), trim(value), next, origin + ": ");
    cfg = next;
}

void apply_config_file(const std::string &path, gentrack_config &cfg, bool validate)
{
    const std::vector<std::string> lines = read_text_lines(path);
    gentrack_config next = cfg;
    next.struct_size = sizeof(gentrack_config); // this tool's header: files do not carry it
    for (std::size_t i = 0; i < lines.size(); i++) {
        const std::string prefix = path + ":" + std::to_string(i + 1) + ": ";
        const std::string_view text = trim(lines[i]);
        if (text.empty() || text[0] == '#' || text[0] == ';')
            continue;
        const std::size_t eq = text.find('=');
        if (eq == std::string_view::npos)
            throw ToolError(prefix + "expected 'key = value', got " + quote(text, 60));
        const std::string_view key = trim(text.substr(0, eq));
        if (key.empty())
            throw ToolError(prefix + "missing key before '='");
        std::string_view value = text.substr(eq + 1);
        value = trim(value.substr(0, value.find_first_of("#;")));
        set_field(key, value, next, prefix);
    }
    if (validate)
        check_config(next, path);
    cfg = next;
}

std::string format_config(const gentrack_config &cfg)
{
    std::size_t key_width = 0;
    std::vector<std::string> values;
    for (const ConfigField &f : kFields) {
        key_width = std::max(key_width, std::strlen(f.name));
        values.push_back(format_value(cfg, f));
    }
    constexpr std::size_t value_width = 12;
    std::string out = std::string("# gentrack ") + gentrack_version() +
                      " configuration: key = value, '#' starts a comment\n";
    for (std::size_t i = 0; i < values.size(); i++) {
        const ConfigField &f = kFields[i];
        std::string line = f.name;
        line.append(key_width - line.size(), ' ');
        line += " = " + values[i];
        line.append(values[i].size() < value_width ? value_width - values[i].size() : 0, ' ');
        line += "  # ";
        line += f.description;
        if (f.type == FieldType::RECT) {
            const std::size_t k = (f.offset - offsetof(gentrack_config, entrances)) / sizeof(gentrack_rect);
            if (k >= cfg.n_entrances)
                line += " (unused: n_entrances = " + std::to_string(cfg.n_entrances) + ")";
        }
        out += line + "\n";
    }
    return out;
}

uint32_t parse_assoc_mode(const std::string &name)
{
    if (name == "auto")
        return GENTRACK_ASSOC_AUTO;
    if (name == "clustered")
        return GENTRACK_ASSOC_CLUSTERED;
    if (name == "region")
        return GENTRACK_ASSOC_REGION;
    if (name == "global")
        return GENTRACK_ASSOC_GLOBAL;
    throw ToolError("--assoc: unknown mode " + quote(name) + "; available: auto, clustered, region, global");
}

} // namespace gtk
