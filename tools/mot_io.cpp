// MOTChallenge files: seqinfo.ini (through inih), det.txt and results.
#include "mot_io.hpp"
#include "text.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <string_view>
#include <system_error>

#include <ini.h>

namespace gtk {
namespace {

namespace fs = std::filesystem;

std::string where(const std::string &path, int line)
{
    return path + ":" + std::to_string(line) + ": ";
}

std::string plural(long long n, const char *one, const char *many)
{
    return std::to_string(n) + " " + (n == 1 ? one : many);
}



// For a decimal literal that std::from_chars found out of range: true when it
// overflows (its magnitude is huge), false when it underflows (tiny).
bool literal_overflows(std::string_view s)
{
    std::size_t i = (!s.empty() && s[0] == '-') ? 1 : 0;
    long long int_digits = 0, frac_zeros = 0;
    bool nonzero = false, frac = false;
    for (; i < s.size() && s[i] != 'e' && s[i] != 'E'; i++) {
        const char c = s[i];
        if (c == '.') {
            frac = true;
        } else if (!frac) {
            if (nonzero || c != '0') {
                nonzero = true;
                int_digits++;
            }
        } else if (!nonzero) {
            if (c == '0')
                frac_zeros++;
            else
                nonzero = true;
        }
    }
    long long exponent = 0;
    if (i < s.size()) {
        std::string_view e = s.substr(i + 1);
        const bool neg = !e.empty() && e[0] == '-';
        if (!e.empty() && (e[0] == '+' || e[0] == '-'))
            e.remove_prefix(1);
        const auto r = std::from_chars(e.data(), e.data() + e.size(), exponent);
        if (r.ec == std::errc::result_out_of_range)
            return !neg;
        if (neg)
            exponent = -exponent;
    }
    // |magnitude| is at most the literal's length: an exponent clamped far
    // beyond that decides the same, and the sum cannot overflow
    // ("1e9223372036854775807" is huge, not tiny)
    constexpr long long kExponentLimit = 1000000000000000000LL;
    exponent = std::clamp(exponent, -kExponentLimit, kExponentLimit);
    const long long magnitude = int_digits > 0 ? int_digits : -frac_zeros;
    return magnitude + exponent > 0;
}

// A complete decimal number ("12", "-3.5e2", "nan", "inf"; an optional leading
// '+'), independent of the locale. Out-of-range literals become +-inf or +-0
// as strtod would make them.
bool parse_double(std::string_view s, double &out)
{
    if (!s.empty() && s[0] == '+') {
        s.remove_prefix(1);
        if (!s.empty() && (s[0] == '+' || s[0] == '-'))
            return false;
    }
    if (s.empty())
        return false;
    const char *end = s.data() + s.size();
    double v = 0.0;
    const auto r = std::from_chars(s.data(), end, v);
    if (r.ptr != end || r.ec == std::errc::invalid_argument)
        return false;
    if (r.ec == std::errc::result_out_of_range) {
        const bool neg = s[0] == '-';
        v = literal_overflows(s) ? std::numeric_limits<double>::infinity() : 0.0;
        if (neg)
            v = -v;
    }
    out = v;
    return true;
}

// An integer ("12", or an integral number such as "12.0" or "1.2e1").
// Values beyond +-1e18 are clamped there (still "too large" for any check),
// on both paths: a 19-digit integer fits a long long and is clamped too.
constexpr long long kIntegerLimit = 1000000000000000000LL;

bool parse_integral(std::string_view s, long long &out)
{
    std::string_view t = s;
    if (!t.empty() && t[0] == '+')
        t.remove_prefix(1);
    if (!t.empty() && (t.data() == s.data() || (t[0] >= '0' && t[0] <= '9'))) {
        const char *end = t.data() + t.size();
        long long v = 0;
        const auto r = std::from_chars(t.data(), end, v);
        if (r.ec == std::errc() && r.ptr == end) {
            out = std::clamp(v, -kIntegerLimit, kIntegerLimit);
            return true;
        }
    }
    double d = 0.0;
    if (!parse_double(s, d) || !std::isfinite(d) || d != std::floor(d))
        return false;
    out = d > 1e18 ? kIntegerLimit : d < -1e18 ? -kIntegerLimit : static_cast<long long>(d);
    return true;
}

// double to float without undefined behaviour for values beyond float's range.
float to_float(double d)
{
    if (std::isnan(d))
        return std::numeric_limits<float>::quiet_NaN();
    if (d > static_cast<double>(std::numeric_limits<float>::max()))
        return std::numeric_limits<float>::infinity();
    if (d < -static_cast<double>(std::numeric_limits<float>::max()))
        return -std::numeric_limits<float>::infinity();
    return static_cast<float>(d);
}

// ---- seqinfo.ini through inih ----------------------------------------------

struct IniValue {
    std::string value;
    int line;
};

struct IniContext {
    const std::vector<std::string> *lines;
    std::size_t next = 0;     // next line to hand to inih
    int line = 0;             // 1-based number of the line inih is parsing
    int too_long_line = 0;    // first line longer than inih's buffer
    std::map<std::string, IniValue> keys; // [Sequence] keys, lower case
};

std::string lower(std::string s)
{
    for (char &c : s)
        if (c >= 'A' && c <= 'Z')
            c = static_cast<char>(c - 'A' + 'a');
    return s;
}

// fgets-style reader: one physical line per call, so ctx->line is the number
// of the line the handler is being called for.
char *ini_reader(char *str, int num, void *stream)
{
    IniContext *ctx = static_cast<IniContext *>(stream);
    if (ctx->next >= ctx->lines->size() || num < 2)
        return nullptr;
    const std::string &l = (*ctx->lines)[ctx->next++];
    ctx->line = static_cast<int>(ctx->next);
    std::size_t n = l.size();
    if (n + 2 > static_cast<std::size_t>(num)) {
        if (!ctx->too_long_line)
            ctx->too_long_line = ctx->line;
        n = 0; // hand inih an empty line; the error is reported afterwards
    }
    std::memcpy(str, l.data(), n);
    str[n] = '\n';
    str[n + 1] = '\0';
    return str;
}

int ini_handler(void *user, const char *section, const char *name, const char *value)
{
    IniContext *ctx = static_cast<IniContext *>(user);
    if (lower(section) == "sequence")
        ctx->keys[lower(name)] = IniValue{value ? value : "", ctx->line};
    return 1;
}

} // namespace

bool parse_number(std::string_view s, double &out)
{
    return parse_double(s, out);
}

bool parse_integer(std::string_view s, long long &out)
{
    return parse_integral(s, out);
}

std::vector<std::string> read_text_lines(const std::string &path)
{
    std::error_code ec;
    if (fs::is_directory(path, ec))
        throw ToolError(path + ": is a directory, expected a file");
    std::ifstream in(path, std::ios::binary);
    if (!in.is_open()) {
        const int err = errno;
        throw ToolError(path + ": cannot open: " + (err ? std::strerror(err) : "unknown error"));
    }
    std::vector<std::string> lines;
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r')
            line.pop_back();
        if (lines.empty() && line.compare(0, 3, "\xEF\xBB\xBF") == 0)
            line.erase(0, 3);
        lines.push_back(line);
    }
    if (in.bad())
        throw ToolError(path + ": read error");
    return lines;
}

SeqInfo read_seqinfo(const std::string &path)
{
    const std::vector<std::string> lines = read_text_lines(path);
    IniContext ctx;
    ctx.lines = &lines;
    const int rc = ini_parse_stream(ini_reader, &ctx, ini_handler, &ctx);
    if (ctx.too_long_line && (rc <= 0 || ctx.too_long_line < rc))
        throw ToolError(where(path, ctx.too_long_line) + "line too long for an INI file");
    if (rc > 0) {
        const std::string text(trim(lines[static_cast<std::size_t>(rc) - 1]));
        throw ToolError(where(path, rc) + "malformed INI line " + quote(text) +
                        " (expected '[section]' or 'key = value')");
    }
    if (rc < 0)
        throw ToolError(path + ": cannot parse (inih error " + std::to_string(rc) + ")");
    if (ctx.keys.empty())
        throw ToolError(path + ": no [Sequence] section (is this a MOTChallenge seqinfo.ini?)");

    SeqInfo seq;
    auto find = [&](const char *key) -> const IniValue * {
        const auto it = ctx.keys.find(lower(key));
        return it == ctx.keys.end() ? nullptr : &it->second;
    };
    auto positive = [&](const char *key, long long limit) -> int {
        const IniValue *v = find(key);
        if (!v)
            throw ToolError(path + ": missing key '" + key + "' in [Sequence]");
        long long n = 0;
        if (!parse_integral(trim(v->value), n))
            throw ToolError(where(path, v->line) + key + " = " + quote(v->value) + " is not an integer");
        if (n <= 0)
            throw ToolError(where(path, v->line) + key + " must be positive, got " + std::to_string(n));
        if (n > limit)
            throw ToolError(where(path, v->line) + key + " = " + std::to_string(n) + " exceeds " +
                            (limit == GENTRACK_IMAGE_LIMIT ? "GENTRACK_IMAGE_LIMIT (" : "the limit (") +
                            std::to_string(limit) + ")");
        return static_cast<int>(n);
    };
    seq.seq_length = positive("seqLength", std::numeric_limits<int>::max());
    seq.width = positive("imWidth", GENTRACK_IMAGE_LIMIT);
    seq.height = positive("imHeight", GENTRACK_IMAGE_LIMIT);

    if (const IniValue *v = find("frameRate")) {
        double r = 0.0;
        if (!parse_double(trim(v->value), r) || !std::isfinite(r))
            throw ToolError(where(path, v->line) + "frameRate = " + quote(v->value) + " is not a number");
        if (r < 0.5 || r > 1e6)
            throw ToolError(where(path, v->line) + "frameRate must be in [0.5, 1000000], got " + quote(v->value));
        seq.frame_rate = r;
    }
    // Empty optional values keep their defaults.
    if (const IniValue *v = find("imDir"); v && !trim(v->value).empty())
        seq.im_dir = std::string(trim(v->value));
    if (const IniValue *v = find("imExt"); v && !trim(v->value).empty()) {
        seq.im_ext = std::string(trim(v->value));
        if (seq.im_ext[0] != '.')
            seq.im_ext.insert(0, ".");
    }
    if (const IniValue *v = find("name"); v && !trim(v->value).empty()) {
        seq.name = std::string(trim(v->value));
    } else {
        std::error_code ec;
        fs::path abs = fs::absolute(fs::path(path), ec);
        if (ec)
            abs = fs::path(path);
        seq.name = abs.lexically_normal().parent_path().filename().string();
    }
    return seq;
}

// ---- det.txt ----------------------------------------------------------------

namespace {

// One warning kind: how many rows and the first line.
struct Tally {
    long long count = 0;
    int first_line = 0;
    void add(int line)
    {
        if (count++ == 0)
            first_line = line;
    }
    std::string first() const { return " (first at line " + std::to_string(first_line) + ")"; }
};

const char *const kFieldNames[7] = {"frame", "id", "x", "y", "w", "h", "conf"};

} // namespace

DetFile read_detections(const std::string &path, const SeqInfo &seq)
{
    const std::vector<std::string> lines = read_text_lines(path);
    DetFile out;
    Tally beyond, nonfinite, nonpositive, outside, conf_range;
    int order_line = 0, order_frame = 0, order_prev = 0;
    int prev_frame = 0;
    long long data_lines = 0;
    const double width = seq.width, height = seq.height;

    for (std::size_t li = 0; li < lines.size(); li++) {
        const int line = static_cast<int>(li + 1);
        const std::string_view text = trim(lines[li]);
        if (text.empty() || text[0] == '#')
            continue;
        data_lines++;

        std::string_view fields[7];
        std::size_t n = 0, start = 0;
        for (;;) {
            const std::size_t comma = text.find(',', start);
            if (n < 7)
                fields[n] = trim(text.substr(start, comma == std::string_view::npos ? comma : comma - start));
            n++;
            if (comma == std::string_view::npos)
                break;
            start = comma + 1;
        }
        if (n < 7)
            throw ToolError(where(path, line) + "expected at least 7 comma-separated fields " +
                            "(frame,id,x,y,w,h,conf), found " + std::to_string(n));
        double v[7];
        for (int i = 0; i < 7; i++)
            if (!parse_double(fields[i], v[i]))
                throw ToolError(where(path, line) + "field " + std::to_string(i + 1) + " (" + kFieldNames[i] +
                                ") is not a number: " + quote(fields[i]));
        long long frame = 0;
        if (!parse_integral(fields[0], frame))
            throw ToolError(where(path, line) + "frame " + quote(fields[0]) + " is not an integer");
        if (frame < 1)
            throw ToolError(where(path, line) + "frame " + std::to_string(frame) +
                            " is before the first frame (MOTChallenge frames start at 1)");
        if (seq.seq_length > 0 && frame > seq.seq_length) {
            beyond.add(line);
            continue;
        }
        if (frame > std::numeric_limits<int>::max())
            throw ToolError(where(path, line) + "frame " + std::to_string(frame) + " is too large");

        gentrack_detection det{};
        det.x = to_float(v[2]);
        det.y = to_float(v[3]);
        det.w = to_float(v[4]);
        det.h = to_float(v[5]);
        det.confidence = to_float(v[6]);
        det.class_id = 0;
        if (!std::isfinite(det.x) || !std::isfinite(det.y) || !std::isfinite(det.w) || !std::isfinite(det.h) ||
            !std::isfinite(det.confidence)) {
            nonfinite.add(line);
            continue;
        }
        if (det.w <= 0.0f || det.h <= 0.0f) {
            nonpositive.add(line);
            continue;
        }
        const double x = det.x, y = det.y, w = det.w, h = det.h;
        if (x + w <= 0.0 || y + h <= 0.0 || (seq.width > 0 && x >= width) || (seq.height > 0 && y >= height)) {
            outside.add(line);
            continue;
        }
        if (det.confidence < 0.0f || det.confidence > 1.0f)
            conf_range.add(line);
        const int f = static_cast<int>(frame);
        if (f < prev_frame && !order_line) {
            order_line = line;
            order_frame = f;
            order_prev = prev_frame;
        }
        prev_frame = std::max(prev_frame, f);
        out.rows.push_back(DetRow{f, det, line});
    }

    std::vector<std::string> bodies;
    if (beyond.count)
        bodies.push_back("skipped " + plural(beyond.count, "box", "boxes") + " in frames after seqLength " +
                         std::to_string(seq.seq_length) + beyond.first());
    if (nonfinite.count)
        bodies.push_back("skipped " + plural(nonfinite.count, "box", "boxes") + " with NaN or infinite values" +
                         nonfinite.first());
    if (nonpositive.count)
        bodies.push_back("skipped " + plural(nonpositive.count, "box", "boxes") +
                         " with zero or negative width or height" + nonpositive.first());
    if (outside.count)
        bodies.push_back("skipped " + plural(outside.count, "box", "boxes") + " entirely outside the " +
                         std::to_string(seq.width) + "x" + std::to_string(seq.height) + " image" +
                         outside.first());
    if (conf_range.count)
        bodies.push_back("kept " + plural(conf_range.count, "box", "boxes") + " with confidence outside [0,1]" +
                         conf_range.first() + ": scores on the detector's own scale, which the tracker reads by "
                         "score_scale (0, the default: relative to their running score_quantile)");
    if (order_line)
        bodies.push_back("frames are not in increasing order (first at line " + std::to_string(order_line) +
                         ": frame " + std::to_string(order_frame) + " after frame " + std::to_string(order_prev) +
                         "); rows were sorted by frame");

    if (out.rows.empty()) {
        std::string msg = path + ": no detections";
        if (data_lines == 0) {
            msg += " (no data lines)";
        } else {
            msg += " (every row was skipped: ";
            for (std::size_t i = 0; i < bodies.size(); i++)
                msg += (i ? "; " : "") + bodies[i];
            msg += ")";
        }
        throw ToolError(msg);
    }
    for (const std::string &b : bodies)
        out.warnings.push_back(path + ": " + b);

    if (order_line)
        std::stable_sort(out.rows.begin(), out.rows.end(),
                         [](const DetRow &a, const DetRow &b) { return a.frame < b.frame; });
    int run = 0;
    for (std::size_t i = 0; i < out.rows.size(); i++) {
        if (i == 0 || out.rows[i].frame != out.rows[i - 1].frame) {
            out.frames_with_dets++;
            run = 0;
        }
        out.max_per_frame = std::max(out.max_per_frame, ++run);
    }
    return out;
}

std::vector<FrameDets> by_frame(const DetFile &file, int seq_length)
{
    // one element per frame that has a row, never one per frame number: a
    // seqinfo.ini that claims 2e9 frames and a row at frame 2e9 must not make
    // a 2-row det.txt allocate gigabytes
    const auto earlier = [](const DetRow &a, const DetRow &b) { return a.frame < b.frame; };
    const std::vector<DetRow> *rows = &file.rows;
    std::vector<DetRow> sorted; // read_detections sorts; a DetFile made otherwise may not be
    if (!std::is_sorted(rows->begin(), rows->end(), earlier)) {
        sorted = file.rows;
        std::stable_sort(sorted.begin(), sorted.end(), earlier);
        rows = &sorted;
    }
    std::vector<FrameDets> frames;
    for (const DetRow &r : *rows) {
        if (r.frame < 1)
            continue;
        if (seq_length > 0 && r.frame > seq_length)
            break;
        if (frames.empty() || frames.back().frame != r.frame)
            frames.push_back(FrameDets{r.frame, {}});
        frames.back().dets.push_back(r.det);
    }
    return frames;
}

// ---- results ------------------------------------------------------------------

namespace {

void append_fixed(std::string &out, float v, int decimals)
{
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, decimals);
    std::string_view s(buf, static_cast<std::size_t>(r.ptr - buf));
    // "-0.00" would be correct but odd in a results file
    if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("0.", 1) == std::string_view::npos)
        s.remove_prefix(1);
    out.append(s);
}

template <typename Int> void append_int(std::string &out, Int v)
{
    char buf[32];
    const auto r = std::to_chars(buf, buf + sizeof buf, v);
    out.append(buf, static_cast<std::size_t>(r.ptr - buf));
}

} // namespace

PartialFile::PartialFile(const std::string &path) : path_(path), partial_(path + ".partial")
{
    const fs::path parent = fs::path(path).parent_path();
    if (!parent.empty()) {
        std::error_code ec;
        fs::create_directories(parent, ec);
        if (ec)
            throw ToolError(path + ": cannot create directory '" + parent.string() + "': " + ec.message());
    }
    file_ = std::fopen(partial_.c_str(), "wb");
    if (!file_) {
        const int err = errno;
        throw ToolError(path + ": cannot create " + partial_ + ": " + std::strerror(err));
    }
}

PartialFile::~PartialFile()
{
    if (file_)
        std::fclose(file_);
    if (!committed_)
        std::remove(partial_.c_str());
}

void PartialFile::put(const std::string &s)
{
    if (committed_ || !file_)
        throw ToolError(path_ + ": write after commit()");
    if (std::fwrite(s.data(), 1, s.size(), file_) != s.size()) {
        const int err = errno;
        throw ToolError(path_ + ": cannot write " + partial_ + ": " + std::strerror(err));
    }
}

void PartialFile::commit()
{
    if (committed_ || !file_)
        throw ToolError(path_ + ": commit() called again after it succeeded or failed");
    errno = 0;
    const bool failed_before = std::ferror(file_) != 0;
    const bool flush_failed = std::fflush(file_) != 0;
    int err = errno;
    const bool close_failed = std::fclose(file_) != 0;
    if (!err)
        err = errno;
    file_ = nullptr;
    if (failed_before || flush_failed || close_failed) {
        std::remove(partial_.c_str());
        throw ToolError(path_ + ": cannot write " + partial_ + ": " + (err ? std::strerror(err) : "I/O error"));
    }
    if (std::rename(partial_.c_str(), path_.c_str()) != 0) {
        err = errno;
        std::remove(partial_.c_str());
        throw ToolError(path_ + ": cannot rename " + partial_ + " to it: " + std::strerror(err));
    }
    committed_ = true;
}

namespace {
const std::string &results_path(const std::string &path)
{
    if (path.empty())
        throw ToolError("results file: the path is empty");
    return path;
}
} // namespace

ResultsWriter::ResultsWriter(const std::string &path) : file_(results_path(path)) {}

void ResultsWriter::write(int frame, uint32_t id, float x, float y, float w, float h, float conf)
{
    write_row(frame, id, x, y, w, h, conf);
}

void ResultsWriter::write_detection(int frame, float x, float y, float w, float h, float conf)
{
    write_row(frame, -1, x, y, w, h, conf);
}

void ResultsWriter::write_row(int frame, long long id, float x, float y, float w, float h, float conf)
{
    if (file_.committed())
        throw ToolError(path() + ": write after commit()");
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(w) || !std::isfinite(h) || !std::isfinite(conf))
        throw ToolError(path() + ": frame " + std::to_string(frame) + ", id " + std::to_string(id) +
                        ": refusing to write a non-finite box");
    std::string line;
    line.reserve(96);
    append_int(line, frame);
    line += ',';
    append_int(line, id);
    for (float v : {x, y, w, h}) {
        line += ',';
        append_fixed(line, v, 2);
    }
    line += ',';
    append_fixed(line, conf, 3);
    line += ",-1,-1,-1\n";
    file_.put(line);
    rows_++;
}

void ResultsWriter::write(int frame, const gentrack_track &track)
{
    write(frame, track.id, track.x, track.y, track.w, track.h, track.confidence);
}

void ResultsWriter::commit()
{
    file_.commit();
}

} // namespace gtk
