// gentrack_config by name: the field table, config files, --set strings and
// the printed configuration.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
}

#include "config_file.hpp"

namespace fs = std::filesystem;

namespace {

std::string g_dir;
int g_files = 0;

int group_setup(void **state)
{
    (void)state;
    std::string tmpl = (fs::temp_directory_path() / "gentrack-test-config-XXXXXX").string();
    if (!mkdtemp(tmpl.data()))
        return -1;
    g_dir = tmpl;
    return 0;
}

int group_teardown(void **state)
{
    (void)state;
    std::error_code ec;
    fs::remove_all(g_dir, ec);
    return ec ? -1 : 0;
}

// A new file with content; returns its path.
std::string write_file(const std::string &content)
{
    const std::string p = g_dir + "/cfg" + std::to_string(++g_files) + ".ini";
    std::ofstream out(p, std::ios::binary);
    out << content;
    out.close();
    assert_true(out.good());
    return p;
}

template <typename F> std::string error_of(F f)
{
    try {
        f();
    } catch (const gtk::ToolError &e) {
        return e.what();
    } catch (const std::exception &e) {
        fail_msg("expected gtk::ToolError, got another exception: %s", e.what());
    }
    fail_msg("expected gtk::ToolError, nothing was thrown");
    return {};
}

#define EXPECT_CONTAINS(text, sub)                                                                  \
    do {                                                                                           \
        const std::string t_ = (text), s_ = (sub);                                                 \
        if (t_.find(s_) == std::string::npos)                                                      \
            fail_msg("'%s' does not contain '%s'", t_.c_str(), s_.c_str());                       \
    } while (0)

#define EXPECT_STR(a, b) assert_string_equal(std::string(a).c_str(), std::string(b).c_str())

gentrack_config defaults()
{
    gentrack_config c;
    std::memset(&c, 0, sizeof c);
    gentrack_config_default(&c);
    return c;
}

bool same(const gentrack_config &a, const gentrack_config &b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}

std::size_t size_of(gtk::FieldType t)
{
    switch (t) {
    case gtk::FieldType::U32: return 4;
    case gtk::FieldType::F32: return 4;
    case gtk::FieldType::U64: return 8;
    case gtk::FieldType::RECT: return sizeof(gentrack_rect);
    }
    return 0;
}

// ---- the table ----------------------------------------------------------------

// Names are unique, every byte of the struct is covered once, names match the
// struct (spot checks of offsets), and every entry has a description.
void test_table(void **state)
{
    (void)state;
    const auto &fields = gtk::config_fields();
    assert_int_equal(fields.size(), 24 + 54 + 4 + 1 + 1); /* u32, f32, entrances, n_entrances, seed */
    std::set<std::string> names;
    std::vector<int> covered(sizeof(gentrack_config), 0);
    for (const gtk::ConfigField &f : fields) {
        assert_true(names.insert(f.name).second);
        assert_non_null(f.description);
        assert_true(std::strlen(f.description) > 5);
        assert_null(std::strchr(f.description, '\n'));
        for (std::size_t i = 0; i < size_of(f.type); i++)
            covered[f.offset + i]++;
    }
    /* every byte but struct_size's, which gentrack_config_default sets */
    for (std::size_t i = 0; i < covered.size(); i++)
        assert_int_equal(covered[i], i < sizeof(uint32_t) ? 0 : 1);
    auto offset_of = [&](const char *name) -> std::size_t {
        for (const gtk::ConfigField &f : fields)
            if (std::strcmp(f.name, name) == 0)
                return f.offset;
        fail_msg("no key %s", name);
        return 0;
    };
    assert_int_equal(offset_of("max_targets"), offsetof(gentrack_config, max_targets));
    assert_int_equal(offset_of("pair_radius"), offsetof(gentrack_config, pair_radius));
    assert_int_equal(offset_of("cost_confidence_weight"), offsetof(gentrack_config, cost_confidence_weight));
    assert_int_equal(offset_of("seed"), offsetof(gentrack_config, seed));
    assert_int_equal(offset_of("n_entrances"), offsetof(gentrack_config, n_entrances));
    assert_int_equal(offset_of("entrance2"), offsetof(gentrack_config, entrances) + 2 * sizeof(gentrack_rect));
}

// Setting each key by name changes exactly that field (plus n_entrances for an
// entrance) to exactly the value given.
void test_every_key_sets_its_field(void **state)
{
    (void)state;
    for (const gtk::ConfigField &f : gtk::config_fields()) {
        const gentrack_config before = defaults();
        gentrack_config after = before;
        const char *value = nullptr;
        unsigned char expect[16];
        switch (f.type) {
        case gtk::FieldType::U32: {
            value = "4000000007";
            const uint32_t v = 4000000007u;
            std::memcpy(expect, &v, 4);
            break;
        }
        case gtk::FieldType::U64: {
            value = "0x123456789abcdef0";
            const uint64_t v = 0x123456789abcdef0ull;
            std::memcpy(expect, &v, 8);
            break;
        }
        case gtk::FieldType::F32: {
            value = "-0.3125";
            const float v = -0.3125f;
            std::memcpy(expect, &v, 4);
            break;
        }
        case gtk::FieldType::RECT: {
            value = " 1.5 , -2,3e2,0.25 ";
            const gentrack_rect r{1.5f, -2.0f, 300.0f, 0.25f};
            std::memcpy(expect, &r, sizeof r);
            break;
        }
        }
        gtk::apply_config_string(f.name, value, after);
        const unsigned char *a = reinterpret_cast<const unsigned char *>(&after);
        const unsigned char *b = reinterpret_cast<const unsigned char *>(&before);
        const std::size_t n_off = offsetof(gentrack_config, n_entrances);
        for (std::size_t i = 0; i < sizeof(gentrack_config); i++) {
            if (i >= f.offset && i < f.offset + size_of(f.type)) {
                if (a[i] != expect[i - f.offset])
                    fail_msg("key %s: byte %zu not set", f.name, i);
            } else if (f.type == gtk::FieldType::RECT && i >= n_off && i < n_off + 4) {
                continue;
            } else if (a[i] != b[i]) {
                fail_msg("key %s changed byte %zu outside its field", f.name, i);
            }
        }
        if (f.type == gtk::FieldType::RECT) {
            const uint32_t k =
                static_cast<uint32_t>((f.offset - offsetof(gentrack_config, entrances)) / sizeof(gentrack_rect));
            assert_int_equal(after.n_entrances, k + 1);
        }
    }
}

// ---- round trip -----------------------------------------------------------------

// A valid configuration with awkward values in every field.
gentrack_config unusual()
{
    gentrack_config c = defaults();
    c.max_targets = 17;
    c.max_detections = 33;
    c.particles = 5;
    c.pso_iterations = 0;
    c.history_len = 9;
    c.regression_window = 4;
    c.descriptor_len = 12;
    c.image_width = 1279;
    c.image_height = 721;
    c.grid_cell = 7;
    c.solver_capacity = 99;
    c.weak_max_age_s = 41.5f;
    c.confirm_hits = 3;
    c.frame_rate = 14.985f;
    c.max_coast_s = 13.0f / 7.0f;
    c.report_coast_s = 0.1f / 7.0f;
    c.velocity_model = GENTRACK_VELOCITY_REGRESSION;
    c.coast_model = GENTRACK_COAST_PAPER;
    c.filter_gain_x = std::nextafter(1.0f, 0.0f);
    c.filter_gain_v = 1e-39f; // subnormal
    c.coast_spread = 999.5f;
    c.size_gate = 1.0000001f;
    c.appearance_weight = 0.999f;
    c.appearance_distance = 2.0f;
    c.appearance_rate = 1e-38f;
    c.reid_s = 0.0f;
    c.reid_similarity = 0.123456789f;
    c.reid_radius = 99.99f;
    c.box_noise = 0.1f / 3.0f;
    c.velocity_noise = 1e-40f; // subnormal
    c.noise_share = 1.0f / 3.0f;
    c.velocity_share = 1.0f - c.noise_share;
    c.box_noise_bound = std::nextafter(1.0f, 2.0f);
    c.velocity_noise_bound = 0.7f;
    c.max_speed = 999.875f;
    c.fitness_history_weight = 0.1f;
    c.fitness_personal_weight = 0.2f;
    c.fitness_social_weight = 0.7f;
    c.fitness_appearance_weight = 0.0f;
    c.fitness_motion_weight = 1.0f;
    c.fitness_motion_range = 3.14159265f;
    c.social_position_weight = 0.6f;
    c.social_velocity_weight = 0.4f;
    c.neighbour_radius = 2.71828183f;
    c.pso_cognitive = 2.0000002f;
    c.pso_social = 2.1f;
    c.cost_motion_weight = 0.3f;
    c.cost_confidence_weight = 0.3f;
    c.cost_penalty_weight = 0.4f;
    c.cost_iou_weight = 0.55f;
    c.cost_distance_weight = 0.45f;
    c.iou_height_weight = 1e-7f;
    c.cost_ceiling = 1.0f;
    c.recovery_threshold = 0.33f;
    c.penalty_onset = 1.0000001f;
    c.entrance_penalty = 0.25f;
    c.neighbour_follow_cosine = -0.0f;
    c.global_best_trust = 0.99f;
    c.coast_min_speed = 999999.9f;
    c.grid_inflate = 4.0f;
    c.pair_radius = 1.2345678f;
    c.birth_confidence = 0.05f;
    c.report_penalty = 0.9f;
    c.n_entrances = 2;
    c.entrances[0] = gentrack_rect{1.5f, 2.25f, 100.125f, 3e-5f};
    c.entrances[1] = gentrack_rect{-10.0f, -20.0f, 0.0f, 0.0f};
    c.entrances[2] = gentrack_rect{7.0f, 8.0f, 9.0f, 10.0f}; // unused, not zero
    c.entrances[3] = gentrack_rect{0.1f, 0.2f, 0.3f, 0.4f};
    c.seed = UINT64_MAX - 12345u;
    return c;
}

void test_round_trip(void **state)
{
    (void)state;
    const gentrack_config configs[] = {defaults(), unusual()};
    for (const gentrack_config &orig : configs) {
        assert_int_equal(gentrack_config_validate(&orig), GENTRACK_OK);
        const std::string text = gtk::format_config(orig);
        const std::string p = write_file(text);
        gentrack_config back;
        std::memset(&back, 0x5a, sizeof back); // every field must come from the file
        gtk::apply_config_file(p, back);
        if (!same(orig, back))
            fail_msg("round trip differs; text:\n%s", text.c_str());
        // and the printed form is stable
        EXPECT_STR(gtk::format_config(back), text);
    }
}

// The 0.1 key max_coast (frames) is still read: frames at the frame rate in
// effect when its line is read.
void test_legacy_max_coast(void **state)
{
    (void)state;
    gentrack_config c = defaults();
    gtk::apply_config_file(write_file("frame_rate = 15\nmax_coast = 30\n"), c);
    assert_true(c.max_coast_s == 2.0f);
    c = defaults();
    gtk::apply_config_file(write_file("max_coast = 15\n"), c); // default 30 fps
    assert_true(c.max_coast_s == 0.5f);
    EXPECT_CONTAINS(error_of([&] { gtk::apply_config_file(write_file("max_coast = -3\n"), c); }),
                    "bad value for max_coast");
}

// Every other 0.1 key: a pure rename lands in its 0.2 field unchanged; the
// frame counts and per-frame speeds convert at the frame rate of their line.
void test_legacy_keys(void **state)
{
    (void)state;
    gentrack_config c = defaults();
    gtk::apply_config_file(write_file("eps_x = 0.07\nlambda_D = 2.5\nlambda_d = 0.4\nlambda_p = 0.55\n"
                                      "pso_c1 = 2.2\neta = 3\n"),
                           c);
    assert_true(c.box_noise == 0.07f && c.pair_radius == 2.5f && c.cost_confidence_weight == 0.4f &&
                c.cost_motion_weight == 0.55f && c.pso_cognitive == 2.2f && c.penalty_onset == 3.0f);
    c = defaults();
    gtk::apply_config_file(write_file("frame_rate = 15\nmax_age = 30\nvmax = 0.5\ntau_v = 2\n"), c);
    assert_true(c.weak_max_age_s == 2.0f && c.max_speed == 7.5f && c.coast_min_speed == 30.0f);
    EXPECT_CONTAINS(error_of([&] { gtk::apply_config_file(write_file("max_age = 1.5\n"), c); }),
                    "bad value for max_age");
    EXPECT_CONTAINS(error_of([&] { gtk::apply_config_file(write_file("tau_v = x\n"), c); }),
                    "bad value for tau_v");
    // a written file uses 0.2's keys only (the paper's symbols stay in its comments)
    const std::string text = "\n" + gtk::format_config(defaults());
    for (const char *old : {"\neps_x ", "\nlambda_D ", "\nmax_age ", "\ntau_v ", "\nvmax "})
        assert_true(text.find(old) == std::string::npos);
}

void test_format(void **state)
{
    (void)state;
    const std::string text = gtk::format_config(defaults());
    std::istringstream in(text);
    std::string line;
    std::vector<std::string> lines;
    while (std::getline(in, line))
        lines.push_back(line);
    const auto &fields = gtk::config_fields();
    assert_int_equal(lines.size(), fields.size() + 1); // a header comment, one line per field
    assert_true(lines[0].rfind("# gentrack ", 0) == 0);
    for (std::size_t i = 0; i < fields.size(); i++) {
        const std::string &l = lines[i + 1];
        assert_true(l.rfind(fields[i].name, 0) == 0);
        assert_true(l.find(" = ") != std::string::npos);
        EXPECT_CONTAINS(l, std::string("  # ") + fields[i].description);
    }
    // shortest exact floats, decimal integers; keys padded to one column
    auto line_of = [&](const std::string &key) -> std::string {
        for (const std::string &l : lines)
            if (l.rfind(key + " ", 0) == 0)
                return l;
        fail_msg("no line for %s", key.c_str());
        return {};
    };
    const std::size_t col = line_of("box_noise").find("= ");
    for (const std::string &l : std::vector<std::string>(lines.begin() + 1, lines.end()))
        assert_int_equal(l.find("= "), col);
    EXPECT_CONTAINS(line_of("box_noise"), "= 0.05   ");
    EXPECT_CONTAINS(line_of("max_targets"), "= 256   ");
    EXPECT_CONTAINS(line_of("seed"), "= 11400714819323198485  # ");
    EXPECT_CONTAINS(line_of("entrance0"), "= 0,0,0,0  ");
    EXPECT_CONTAINS(text, "(unused: n_entrances = 0)");
}

// ---- file format ------------------------------------------------------------------

void test_file_syntax(void **state)
{
    (void)state;
    const std::string p = write_file("# a comment\r\n"
                                     "; another comment\r\n"
                                     "\r\n"
                                     "   max_targets=64\r\n"
                                     "max_detections\t =\t 100   # inline comment\r\n"
                                     "particles = +8 ; inline comment\r\n"
                                     "image_width = 0x280\n"
                                     "image_height=480\n"
                                     "box_noise = .05\n"
                                     "velocity_noise = 5e-2\n"
                                     "max_targets = 65\n" // duplicates: the last wins
                                     "seed = 0xFFFFFFFFFFFFFFFF\n"
                                     "entrance1 = 0, 400, 50, 80\n");
    gentrack_config c = defaults();
    gtk::apply_config_file(p, c);
    gentrack_config want = defaults();
    want.max_targets = 65;
    want.max_detections = 100;
    want.particles = 8;
    want.image_width = 640;
    want.image_height = 480;
    want.box_noise = 0.05f;
    want.velocity_noise = 0.05f;
    want.seed = UINT64_MAX;
    want.entrances[1] = gentrack_rect{0, 400, 50, 80};
    want.n_entrances = 2;
    assert_true(same(c, want));

    // an empty file or one with comments only changes nothing
    gentrack_config d = defaults();
    gtk::apply_config_file(write_file(""), d);
    gtk::apply_config_file(write_file("# nothing\n\n"), d);
    assert_true(same(d, defaults()));
}

void test_entrances(void **state)
{
    (void)state;
    gentrack_config c = defaults();
    gtk::apply_config_file(write_file("entrance0 = 1,2,3,4\nn_entrances = 0\n"), c);
    assert_int_equal(c.n_entrances, 0); // the explicit count wins when it comes later
    assert_true(c.entrances[0].x == 1.0f && c.entrances[0].h == 4.0f);
    gtk::apply_config_file(write_file("n_entrances = 1\nentrance2 = 5,6,7,8\n"), c);
    assert_int_equal(c.n_entrances, 3);
    gtk::apply_config_file(write_file("entrance0 = 9,9,9,9\n"), c);
    assert_int_equal(c.n_entrances, 3); // never lowered by an entrance key
    const std::string p = write_file("entrance3 = 0,0,-1,5\n");
    gentrack_config before = c;
    EXPECT_STR(error_of([&] { gtk::apply_config_file(p, c); }),
               p + ": " + gentrack_strerror(GENTRACK_ERR_CFG_ENTRANCES));
    assert_true(same(c, before));
    const std::string q = write_file("n_entrances = 5\n");
    EXPECT_STR(error_of([&] { gtk::apply_config_file(q, c); }),
               q + ": " + gentrack_strerror(GENTRACK_ERR_CFG_ENTRANCES));
}

void test_unknown_key(void **state)
{
    (void)state;
    const std::string p = write_file("max_targets = 10\n# comment\nfoo = 1\n");
    gentrack_config c = defaults();
    const std::string e = error_of([&] { gtk::apply_config_file(p, c); });
    std::string all;
    for (const gtk::ConfigField &f : gtk::config_fields())
        all += (all.empty() ? "" : ", ") + std::string(f.name);
    EXPECT_STR(e, p + ":3: unknown key 'foo'; valid keys: " + all);
    EXPECT_CONTAINS(all, "max_targets, max_detections, particles");
    EXPECT_CONTAINS(all, "entrance0, entrance1, entrance2, entrance3, n_entrances, seed");
    assert_true(same(c, defaults())); // line 1 was not applied either

    const std::string q = write_file("Max_Targets = 10\n");
    EXPECT_CONTAINS(error_of([&] { gtk::apply_config_file(q, c); }),
                    q + ":1: unknown key 'Max_Targets'; did you mean 'max_targets'?; valid keys: max_targets, ");
    const std::string r = write_file("entrances = 1,2,3,4\n");
    EXPECT_CONTAINS(error_of([&] { gtk::apply_config_file(r, c); }), r + ":1: unknown key 'entrances'");
}

struct BadCase {
    const char *line;
    const char *message; // after "path:3: "
};

void test_bad_values(void **state)
{
    (void)state;
    const BadCase cases[] = {
        {"max_targets = abc", "bad value for max_targets: 'abc' is not an unsigned integer"},
        {"max_targets = -1", "bad value for max_targets: '-1' is negative (expected an unsigned integer)"},
        {"max_targets = 4294967296", "bad value for max_targets: '4294967296' is out of range (at most 4294967295)"},
        {"max_targets = 99999999999999999999999",
         "bad value for max_targets: '99999999999999999999999' is out of range (at most 4294967295)"},
        {"max_targets = 12abc", "bad value for max_targets: '12abc' is not an unsigned integer (trailing characters)"},
        {"max_targets = 1.5", "bad value for max_targets: '1.5' is not an unsigned integer (trailing characters)"},
        {"max_targets = 1 2", "bad value for max_targets: '1 2' is not an unsigned integer (trailing characters)"},
        {"max_targets = 0x", "bad value for max_targets: '0x' is not an unsigned integer (trailing characters)"},
        {"max_targets =", "bad value for max_targets: missing value (expected an unsigned integer)"},
        {"max_targets = # no value", "bad value for max_targets: missing value (expected an unsigned integer)"},
        {"seed = -5", "bad value for seed: '-5' is negative (expected an unsigned integer)"},
        {"seed = 18446744073709551616",
         "bad value for seed: '18446744073709551616' is out of range (at most 18446744073709551615)"},
        {"box_noise = abc", "bad value for box_noise: 'abc' is not a number"},
        {"box_noise = 0.1.2", "bad value for box_noise: '0.1.2' is not a number (trailing characters)"},
        {"box_noise = 0,5", "bad value for box_noise: '0,5' is not a number (trailing characters)"},
        {"box_noise = ++1", "bad value for box_noise: '++1' is not a number"},
        {"box_noise = nan", "bad value for box_noise: 'nan' is not finite"},
        {"box_noise = -inf", "bad value for box_noise: '-inf' is not finite"},
        {"box_noise = 1e50", "bad value for box_noise: '1e50' is out of the float range"},
        {"box_noise =   ", "bad value for box_noise: missing value (expected a number)"},
        {"entrance0 = 1,2,3", "bad value for entrance0: '1,2,3' has 3 numbers (expected x,y,w,h)"},
        {"entrance0 = 1,2,3,4,5", "bad value for entrance0: '1,2,3,4,5' has 5 numbers (expected x,y,w,h)"},
        {"entrance0 = 1,2,x,4", "bad value for entrance0: component 3: 'x' is not a number"},
        {"entrance0 = 1,,3,4", "bad value for entrance0: component 2: missing value (expected a number)"},
        {"max_targets 10", "expected 'key = value', got 'max_targets 10'"},
        {"[tracker]", "expected 'key = value', got '[tracker]'"},
        {"= 10", "missing key before '='"},
    };
    for (const BadCase &bc : cases) {
        const std::string p = write_file("# header\nmax_targets = 10\n" + std::string(bc.line) + "\nparticles = 3\n");
        const gentrack_config before = defaults();
        gentrack_config c = before;
        EXPECT_STR(error_of([&] { gtk::apply_config_file(p, c); }), p + ":3: " + bc.message);
        assert_true(same(c, before)); // nothing applied
    }
    // the largest u32 is a valid value (validation then rejects it for max_targets)
    gentrack_config c = defaults();
    gtk::apply_config_string("max_targets", "4294967295", c);
    assert_int_equal(c.max_targets, UINT32_MAX);
}

// A 0.1 key whose conversion at the frame rate is not a finite float is a
// bad value of its line, validated or not: 30 frames at frame_rate 0 are
// inf seconds (0.2 stored max_coast_s = inf when the file was not
// validated; found by fuzzing).
void test_legacy_not_finite(void **state)
{
    (void)state;
    const BadCase cases[] = {
        {"frame_rate = 0\nmax_coast = 30", "bad value for max_coast: '30' frames at frame_rate = 0 is not a finite max_coast_s"},
        {"frame_rate = 0\nmax_age = 0", "bad value for max_age: '0' frames at frame_rate = 0 is not a finite weak_max_age_s"},
        {"frame_rate = 1e-30\nmax_age = 4294967295",
         "bad value for max_age: '4294967295' frames at frame_rate = 1e-30 is not a finite weak_max_age_s"},
        {"frame_rate = 1e30\nvmax = 1e10", "bad value for vmax: '1e10' per frame at frame_rate = 1e+30 is not a finite max_speed"},
        {"frame_rate = -3e38\ntau_v = 2",
         "bad value for tau_v: '2' per frame at frame_rate = -3e+38 is not a finite coast_min_speed"},
    };
    for (const BadCase &bc : cases)
        for (const bool validate : {false, true}) {
            const std::string p = write_file("# header\n" + std::string(bc.line) + "\nparticles = 3\n");
            const gentrack_config before = defaults();
            gentrack_config c = before;
            EXPECT_STR(error_of([&] { gtk::apply_config_file(p, c, validate); }), p + ":3: " + bc.message);
            assert_true(same(c, before)); // nothing applied
        }
    // a --set string alike
    gentrack_config c = defaults();
    gtk::apply_config_string("frame_rate", "0", c);
    const gentrack_config before = c;
    EXPECT_STR(error_of([&] { gtk::apply_config_string("max_coast", "30", c); }),
               "--set: bad value for max_coast: '30' frames at frame_rate = 0 is not a finite max_coast_s");
    assert_true(same(c, before));
    // a finite conversion is stored, even one validation refuses later
    gtk::apply_config_file(write_file("frame_rate = -2\nmax_coast = 30\n"), c, false);
    assert_true(c.max_coast_s == -15.0f);
}

void test_validation_failure(void **state)
{
    (void)state;
    const std::string p = write_file("max_targets = 0\n");
    gentrack_config c = defaults();
    EXPECT_STR(error_of([&] { gtk::apply_config_file(p, c); }),
               p + ": " + gentrack_strerror(GENTRACK_ERR_CFG_MAX_TARGETS));
    assert_true(same(c, defaults()));
    // a weight pair is checked after the whole file, so it can be edited one line at a time
    const std::string q = write_file("noise_share = 0.6\n");
    EXPECT_STR(error_of([&] { gtk::apply_config_file(q, c); }),
               q + ": " + gentrack_strerror(GENTRACK_ERR_CFG_SAMPLING));
    gtk::apply_config_file(write_file("noise_share = 0.6\nvelocity_share = 0.4\n"), c);
    assert_true(c.noise_share == 0.6f && c.velocity_share == 0.4f);
    // the library's own message, with the field named
    const std::string r = write_file("confirm_hits = 1001\n");
    const std::string e = error_of([&] { gtk::apply_config_file(r, c); });
    EXPECT_STR(e, r + ": config: confirm_hits must be in [1, GENTRACK_CONFIRM_HITS_LIMIT]");
}

void test_missing_file(void **state)
{
    (void)state;
    gentrack_config c = defaults();
    const std::string p = g_dir + "/absent.ini";
    EXPECT_CONTAINS(error_of([&] { gtk::apply_config_file(p, c); }), p + ": cannot open");
    EXPECT_CONTAINS(error_of([&] { gtk::apply_config_file(g_dir, c); }), g_dir + ": is a directory");
}

void test_config_string(void **state)
{
    (void)state;
    gentrack_config c = defaults();
    gtk::apply_config_string(" cost_ceiling ", " 0.4 ", c);
    assert_true(c.cost_ceiling == 0.4f);
    // no validation per setting: an intermediate state may be invalid
    gtk::apply_config_string("noise_share", "0.6", c);
    EXPECT_STR(error_of([&] { gtk::check_config(c, "--set"); }),
               std::string("--set: ") + gentrack_strerror(GENTRACK_ERR_CFG_SAMPLING));
    gtk::apply_config_string("velocity_share", "0.4", c);
    gtk::check_config(c, "--set");

    const gentrack_config before = c;
    EXPECT_CONTAINS(error_of([&] { gtk::apply_config_string("bogus", "1", c); }),
                    "--set: unknown key 'bogus'; valid keys: max_targets, ");
    EXPECT_STR(error_of([&] { gtk::apply_config_string("particles", "-2", c); }),
               "--set: bad value for particles: '-2' is negative (expected an unsigned integer)");
    EXPECT_STR(error_of([&] { gtk::apply_config_string("penalty_onset", "x", c, "-s penalty_onset=x"); }),
               "-s penalty_onset=x: bad value for penalty_onset: 'x' is not a number");
    assert_true(same(c, before));
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_table),
        cmocka_unit_test(test_every_key_sets_its_field),
        cmocka_unit_test(test_round_trip),
        cmocka_unit_test(test_legacy_max_coast),
        cmocka_unit_test(test_legacy_keys),
        cmocka_unit_test(test_format),
        cmocka_unit_test(test_file_syntax),
        cmocka_unit_test(test_entrances),
        cmocka_unit_test(test_unknown_key),
        cmocka_unit_test(test_bad_values),
        cmocka_unit_test(test_legacy_not_finite),
        cmocka_unit_test(test_validation_failure),
        cmocka_unit_test(test_missing_file),
        cmocka_unit_test(test_config_string),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
