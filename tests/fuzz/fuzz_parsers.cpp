// libFuzzer harness for the tools' file parsers (docs/security.md, "Fuzzing"):
// tools/mot_io.cpp (det.txt, seqinfo.ini through inih, the number parsers)
// and tools/config_file.cpp (config files and --set strings). No OpenCV.
//
// The first byte picks the parser, the rest is the file (the parsers take a
// path: the input is written to a file in a per-process temporary folder):
//   0  det.txt, with a SeqInfo whose seqLength, imWidth, imHeight come from
//      three more bytes (0 disables a check);
//   1  seqinfo.ini;
//   2  a config file on gentrack_config_default(), validated or not;
//   3  a --set string, "key=value" (split at the first '=');
//   4  parse_number / parse_integer on each comma-separated field;
//   5  a seqinfo.ini and a det.txt separated by a NUL byte: the det.txt is
//      read with what the seqinfo.ini gave.
//
// A gtk::ToolError is the parsers' way of refusing bad input: fine. Any
// other exception, a crash, a sanitizer report, a hang, or a result that
// breaks what mot_io.hpp and config_file.hpp promise (checked below) aborts.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <unistd.h>

#include "config_file.hpp"
#include "mot_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

namespace {

namespace fs = std::filesystem;

[[noreturn]] void violated(const char *what, int line)
{
    std::fprintf(stderr, "fuzz_parsers.cpp:%d: invariant violated: %s\n", line, what);
    std::abort();
}
#define CHECK(c)                                                                                             \
    do {                                                                                                     \
        if (!(c))                                                                                            \
            violated(#c, __LINE__);                                                                          \
    } while (0)

// One folder per process (libFuzzer's -jobs / -workers run several).
std::string g_dir;

void remove_dir()
{
    std::error_code ec;
    if (!g_dir.empty())
        fs::remove_all(g_dir, ec);
}

const std::string &dir()
{
    if (g_dir.empty()) {
        std::string tmpl = (fs::temp_directory_path() / "gentrack-fuzz-XXXXXX").string();
        if (!mkdtemp(tmpl.data()))
            violated("mkdtemp failed", __LINE__);
        g_dir = tmpl;
        std::atexit(remove_dir);
    }
    return g_dir;
}

std::string write_file(const char *name, std::string_view content)
{
    const std::string path = dir() + "/" + name;
    std::FILE *f = std::fopen(path.c_str(), "wb");
    CHECK(f != nullptr);
    CHECK(std::fwrite(content.data(), 1, content.size(), f) == content.size());
    CHECK(std::fclose(f) == 0);
    return path;
}

bool starts_with(const std::string &s, const std::string &prefix)
{
    return s.compare(0, prefix.size(), prefix) == 0;
}

// ---- det.txt ------------------------------------------------------------------

void check_detections(const gtk::DetFile &f, const gtk::SeqInfo &seq, const std::string &path)
{
    CHECK(!f.rows.empty()); // "no usable row at all" is a ToolError
    CHECK(f.warnings.size() <= 6); // at most one per kind
    for (const std::string &w : f.warnings)
        CHECK(starts_with(w, path + ": "));
    int frames = 0, run = 0, most = 0;
    for (std::size_t i = 0; i < f.rows.size(); i++) {
        const gtk::DetRow &r = f.rows[i];
        const gentrack_detection &d = r.det;
        CHECK(r.frame >= 1);
        if (seq.seq_length > 0)
            CHECK(r.frame <= seq.seq_length);
        CHECK(r.line >= 1);
        CHECK(std::isfinite(d.x) && std::isfinite(d.y) && std::isfinite(d.w) && std::isfinite(d.h) &&
              std::isfinite(d.confidence));
        CHECK(d.w > 0.0f && d.h > 0.0f);
        CHECK(d.class_id == 0);
        const double x = d.x, y = d.y, w = d.w, h = d.h;
        CHECK(x + w > 0.0 && y + h > 0.0); // not entirely outside the image
        if (seq.width > 0)
            CHECK(x < seq.width);
        if (seq.height > 0)
            CHECK(y < seq.height);
        if (i > 0) {
            const gtk::DetRow &p = f.rows[i - 1];
            CHECK(p.frame <= r.frame);                   // sorted by frame
            CHECK(p.frame != r.frame || p.line < r.line); // stably
        }
        if (i == 0 || r.frame != f.rows[i - 1].frame) {
            frames++;
            run = 0;
        }
        most = std::max(most, ++run);
    }
    CHECK(f.frames_with_dets == frames);
    CHECK(f.max_per_frame == most);

    // by_frame: every row up to the limit, one element per distinct frame,
    // whatever the frame numbers (memory follows the rows)
    const int last = f.rows.back().frame;
    for (int limit : {seq.seq_length, 0, 1 + last / 2}) {
        const std::vector<gtk::FrameDets> frames_v = gtk::by_frame(f, limit);
        std::size_t next = 0; // the row the next detection must be
        for (std::size_t k = 0; k < frames_v.size(); k++) {
            const gtk::FrameDets &fd = frames_v[k];
            CHECK(!fd.dets.empty());
            CHECK(k == 0 || frames_v[k - 1].frame < fd.frame); // by increasing frame
            if (limit > 0)
                CHECK(fd.frame <= limit);
            for (const gentrack_detection &d : fd.dets) { // in file order
                CHECK(next < f.rows.size());
                const gtk::DetRow &r = f.rows[next++];
                CHECK(r.frame == fd.frame);
                CHECK(std::memcmp(&d, &r.det, sizeof d) == 0);
            }
        }
        CHECK(next == f.rows.size() || (limit > 0 && f.rows[next].frame > limit)); // none left out before the limit
        CHECK(frames_v.size() <= static_cast<std::size_t>(f.frames_with_dets));
        if (limit <= 0 || limit >= last)
            CHECK(frames_v.size() == static_cast<std::size_t>(f.frames_with_dets));
    }
}

void fuzz_detections(std::string_view text, const gtk::SeqInfo &seq)
{
    const std::string path = write_file("det.txt", text);
    try {
        check_detections(gtk::read_detections(path, seq), seq, path);
    } catch (const gtk::ToolError &e) {
        CHECK(starts_with(e.what(), path + ":"));
    }
}

// ---- seqinfo.ini ----------------------------------------------------------------

bool fuzz_seqinfo(std::string_view text, gtk::SeqInfo *out)
{
    const std::string path = write_file("seqinfo.ini", text);
    try {
        const gtk::SeqInfo s = gtk::read_seqinfo(path);
        CHECK(s.seq_length > 0);
        CHECK(s.width >= 1 && s.width <= static_cast<int>(GENTRACK_IMAGE_LIMIT));
        CHECK(s.height >= 1 && s.height <= static_cast<int>(GENTRACK_IMAGE_LIMIT));
        CHECK(std::isfinite(s.frame_rate) && s.frame_rate >= 0.5 && s.frame_rate <= 1e6);
        CHECK(!s.im_ext.empty() && s.im_ext[0] == '.');
        CHECK(!s.im_dir.empty());
        if (out)
            *out = s;
        return true;
    } catch (const gtk::ToolError &e) {
        CHECK(starts_with(e.what(), path + ":"));
        return false;
    }
}

// ---- config files ----------------------------------------------------------------

bool floats_finite(const gentrack_config &cfg)
{
    for (const gtk::ConfigField &f : gtk::config_fields()) {
        const unsigned char *p = reinterpret_cast<const unsigned char *>(&cfg) + f.offset;
        float v[4];
        if (f.type == gtk::FieldType::F32) {
            std::memcpy(v, p, sizeof(float));
            if (!std::isfinite(v[0]))
                return false;
        } else if (f.type == gtk::FieldType::RECT) {
            std::memcpy(v, p, sizeof v);
            for (float x : v)
                if (!std::isfinite(x))
                    return false;
        }
    }
    return true;
}

// format_config's output read back gives the same configuration, bit for bit.
void check_round_trip(const gentrack_config &cfg, bool validate)
{
    const std::string path = write_file("round-trip.cfg", gtk::format_config(cfg));
    gentrack_config back;
    gentrack_config_default(&back);
    back.seed = ~cfg.seed; // every field must come from the file
    try {
        gtk::apply_config_file(path, back, validate);
    } catch (const gtk::ToolError &e) {
        std::fprintf(stderr, "round trip refused: %s\n", e.what());
        violated("format_config output does not read back", __LINE__);
    }
    CHECK(std::memcmp(&back, &cfg, sizeof cfg) == 0);
}

void fuzz_config_file(std::string_view text, bool validate)
{
    const std::string path = write_file("gentrack.cfg", text);
    gentrack_config cfg, before;
    gentrack_config_default(&cfg);
    before = cfg;
    try {
        gtk::apply_config_file(path, cfg, validate);
    } catch (const gtk::ToolError &e) {
        CHECK(starts_with(e.what(), path + ":"));
        CHECK(std::memcmp(&cfg, &before, sizeof cfg) == 0); // unchanged on error
        return;
    }
    if (validate)
        CHECK(gentrack_config_validate(&cfg) == GENTRACK_OK);
    CHECK(cfg.struct_size == sizeof(gentrack_config));
    // f32 values that are not finite are refused ("bad value"), converted
    // 0.1 keys too
    CHECK(floats_finite(cfg));
    check_round_trip(cfg, false);
}

void fuzz_config_string(std::string_view text)
{
    const std::size_t eq = text.find('=');
    const std::string key(text.substr(0, eq));
    const std::string value(eq == std::string_view::npos ? std::string_view() : text.substr(eq + 1));
    gentrack_config cfg, before;
    gentrack_config_default(&cfg);
    before = cfg;
    try {
        gtk::apply_config_string(key, value, cfg, "--set");
    } catch (const gtk::ToolError &e) {
        CHECK(starts_with(e.what(), "--set: "));
        CHECK(std::memcmp(&cfg, &before, sizeof cfg) == 0); // unchanged on error
        return;
    }
    CHECK(floats_finite(cfg));
    check_round_trip(cfg, false);
    try {
        gtk::check_config(cfg, "--set");
    } catch (const gtk::ToolError &e) {
        CHECK(starts_with(e.what(), "--set: "));
        CHECK(gentrack_config_validate(&cfg) != GENTRACK_OK);
        return;
    }
    CHECK(gentrack_config_validate(&cfg) == GENTRACK_OK);
}

// ---- numbers ------------------------------------------------------------------------

void fuzz_numbers(std::string_view text)
{
    std::size_t start = 0;
    for (int fields = 0; fields < 64; fields++) {
        const std::size_t comma = text.find(',', start);
        const std::string_view s = text.substr(start, comma == std::string_view::npos ? comma : comma - start);
        double d = 0.0;
        long long n = 0;
        if (gtk::parse_integer(s, n)) {
            CHECK(n >= -1000000000000000000LL && n <= 1000000000000000000LL); // clamped to +-1e18
            CHECK(gtk::parse_number(s, d));                                 // an integer is a number
        }
        if (gtk::parse_number(s, d)) {
            // the value strtod gives in the C locale, out-of-range literals
            // included (+-inf or +-0 by their magnitude, whatever the exponent)
            const std::string z(s);
            char *end = nullptr;
            const double want = std::strtod(z.c_str(), &end);
            CHECK(end == z.c_str() + z.size());
            CHECK(std::isnan(d) ? std::isnan(want) : std::memcmp(&d, &want, sizeof d) == 0);
        }
        if (gtk::parse_number(s, d) && std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 1e15) {
            CHECK(gtk::parse_integer(s, n));
            CHECK(static_cast<double>(n) == d);
        }
        if (comma == std::string_view::npos)
            break;
        start = comma + 1;
    }
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size == 0)
        return 0;
    const std::string_view rest(reinterpret_cast<const char *>(data) + 1, size - 1);
    try {
        switch (data[0] % 6) {
        case 0: {
            gtk::SeqInfo seq;
            static const int lengths[8] = {0, 1, 5, 100, 1000, 100000, std::numeric_limits<int>::max(), -1};
            const uint8_t a = rest.size() > 0 ? static_cast<uint8_t>(rest[0]) : 0;
            const uint8_t b = rest.size() > 1 ? static_cast<uint8_t>(rest[1]) : 0;
            const uint8_t c = rest.size() > 2 ? static_cast<uint8_t>(rest[2]) : 0;
            seq.seq_length = lengths[a & 7];
            seq.width = b == 0 ? 0 : 8 * b;
            seq.height = c == 0 ? 0 : 8 * c;
            fuzz_detections(rest.substr(rest.size() < 3 ? rest.size() : 3), seq);
            break;
        }
        case 1:
            fuzz_seqinfo(rest, nullptr);
            break;
        case 2:
            fuzz_config_file(rest, (data[0] / 6) & 1);
            break;
        case 3:
            fuzz_config_string(rest);
            break;
        case 4:
            fuzz_numbers(rest);
            break;
        default: {
            const std::size_t nul = rest.find('\0');
            gtk::SeqInfo seq;
            if (fuzz_seqinfo(rest.substr(0, nul), &seq) && nul != std::string_view::npos)
                fuzz_detections(rest.substr(nul + 1), seq);
            break;
        }
        }
    } catch (const gtk::ToolError &e) {
        std::fprintf(stderr, "ToolError escaped a check: %s\n", e.what());
        violated("unexpected ToolError", __LINE__);
    } catch (const std::exception &e) {
        std::fprintf(stderr, "exception other than gtk::ToolError: %s\n", e.what());
        violated("a parser threw something other than gtk::ToolError", __LINE__);
    } catch (...) {
        violated("a parser threw a non-std exception", __LINE__);
    }
    return 0;
}
