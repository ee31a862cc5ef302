// MOTChallenge file I/O of the tools: seqinfo.ini, det.txt policy, results.
#include <chrono>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <sys/resource.h>

extern "C" {
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>

#include <cmocka.h>
}

#include "mot_io.hpp"

namespace fs = std::filesystem;

namespace {

std::string g_dir; // fresh temporary directory of this run

int group_setup(void **state)
{
    (void)state;
    std::string tmpl = (fs::temp_directory_path() / "gentrack-test-mot-io-XXXXXX").string();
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

std::string write_file(const std::string &name, const std::string &content)
{
    const fs::path p = fs::path(g_dir) / name;
    fs::create_directories(p.parent_path());
    std::ofstream out(p, std::ios::binary);
    out << content;
    out.close();
    assert_true(out.good());
    return p.string();
}

std::string read_file(const std::string &path)
{
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

// The ToolError message of f(), failing the test if f() does not throw one.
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

gtk::SeqInfo seq_640x480(int length)
{
    gtk::SeqInfo s;
    s.name = "test";
    s.seq_length = length;
    s.width = 640;
    s.height = 480;
    return s;
}

// ---- seqinfo.ini ------------------------------------------------------------

void test_seqinfo_good(void **state)
{
    (void)state;
    const std::string p = write_file("good/seqinfo.ini", "[Sequence]\n"
                                                         "name=MOT17-02-FRCNN\n"
                                                         "imDir=images\n"
                                                         "frameRate=25\n"
                                                         "seqLength=600\n"
                                                         "imWidth=1920\n"
                                                         "imHeight=1080\n"
                                                         "imExt=.png\n");
    const gtk::SeqInfo s = gtk::read_seqinfo(p);
    EXPECT_STR(s.name, "MOT17-02-FRCNN");
    EXPECT_STR(s.im_dir, "images");
    EXPECT_STR(s.im_ext, ".png");
    assert_true(s.frame_rate == 25.0);
    assert_int_equal(s.seq_length, 600);
    assert_int_equal(s.width, 1920);
    assert_int_equal(s.height, 1080);
}

// Only the required keys, odd case, CRLF, comments, another section, spaces.
void test_seqinfo_defaults(void **state)
{
    (void)state;
    const std::string p = write_file("MOT17-09/seqinfo.ini", "; written by hand\r\n"
                                                             "[Other]\r\n"
                                                             "seqLength = 1\r\n"
                                                             "\r\n"
                                                             "[Sequence]\r\n"
                                                             "# comment\r\n"
                                                             "SEQLENGTH = 525\r\n"
                                                             "imwidth = 640 ; inline comment\r\n"
                                                             "imHeight=480\r\n"
                                                             "imExt=jpeg\r\n");
    const gtk::SeqInfo s = gtk::read_seqinfo(p);
    EXPECT_STR(s.name, "MOT17-09"); // the folder
    EXPECT_STR(s.im_dir, "img1");
    EXPECT_STR(s.im_ext, ".jpeg"); // the '.' is added
    assert_true(s.frame_rate == 30.0);
    assert_int_equal(s.seq_length, 525);
    assert_int_equal(s.width, 640);
    assert_int_equal(s.height, 480);
}

void test_seqinfo_missing_file(void **state)
{
    (void)state;
    const std::string p = g_dir + "/nope/seqinfo.ini";
    const std::string e = error_of([&] { gtk::read_seqinfo(p); });
    EXPECT_CONTAINS(e, p + ": cannot open");
    const std::string d = error_of([&] { gtk::read_seqinfo(g_dir); });
    EXPECT_CONTAINS(d, g_dir + ": is a directory");
}

void test_seqinfo_missing_key(void **state)
{
    (void)state;
    const std::string p = write_file("s1/seqinfo.ini", "[Sequence]\nimWidth=640\nimHeight=480\n");
    EXPECT_STR(error_of([&] { gtk::read_seqinfo(p); }), p + ": missing key 'seqLength' in [Sequence]");
    const std::string q = write_file("s1b/seqinfo.ini", "[Sequence]\nseqLength=10\nimWidth=640\n");
    EXPECT_STR(error_of([&] { gtk::read_seqinfo(q); }), q + ": missing key 'imHeight' in [Sequence]");
    const std::string r = write_file("s1c/seqinfo.ini", "[Seq]\nseqLength=10\n");
    EXPECT_CONTAINS(error_of([&] { gtk::read_seqinfo(r); }), r + ": no [Sequence] section");
    const std::string empty = write_file("s1d/seqinfo.ini", "");
    EXPECT_CONTAINS(error_of([&] { gtk::read_seqinfo(empty); }), empty + ": no [Sequence] section");
}

void test_seqinfo_non_numeric(void **state)
{
    (void)state;
    const std::string p = write_file("s2/seqinfo.ini", "[Sequence]\nseqLength=10\nimWidth=6 40\nimHeight=480\n");
    EXPECT_STR(error_of([&] { gtk::read_seqinfo(p); }), p + ":3: imWidth = '6 40' is not an integer");
    const std::string q = write_file("s2b/seqinfo.ini", "[Sequence]\nseqLength=ten\nimWidth=640\nimHeight=480\n");
    EXPECT_STR(error_of([&] { gtk::read_seqinfo(q); }), q + ":2: seqLength = 'ten' is not an integer");
    const std::string r =
        write_file("s2c/seqinfo.ini", "[Sequence]\nseqLength=10.5\nimWidth=640\nimHeight=480\n");
    EXPECT_CONTAINS(error_of([&] { gtk::read_seqinfo(r); }), r + ":2: seqLength");
    const std::string f =
        write_file("s2d/seqinfo.ini", "[Sequence]\nseqLength=10\nimWidth=640\nimHeight=480\nframeRate=fast\n");
    EXPECT_STR(error_of([&] { gtk::read_seqinfo(f); }), f + ":5: frameRate = 'fast' is not a number");
}

void test_seqinfo_non_positive(void **state)
{
    (void)state;
    const std::string p = write_file("s3/seqinfo.ini", "[Sequence]\nseqLength=10\nimWidth=640\n\nimHeight=-480\n");
    EXPECT_STR(error_of([&] { gtk::read_seqinfo(p); }), p + ":5: imHeight must be positive, got -480");
    const std::string q = write_file("s3b/seqinfo.ini", "[Sequence]\nseqLength=0\nimWidth=640\nimHeight=480\n");
    EXPECT_STR(error_of([&] { gtk::read_seqinfo(q); }), q + ":2: seqLength must be positive, got 0");
    const std::string r = write_file("s3c/seqinfo.ini", "[Sequence]\nseqLength=9\nimWidth=16385\nimHeight=480\n");
    EXPECT_STR(error_of([&] { gtk::read_seqinfo(r); }),
               r + ":3: imWidth = 16385 exceeds GENTRACK_IMAGE_LIMIT (16384)");
    const std::string f =
        write_file("s3d/seqinfo.ini", "[Sequence]\nseqLength=9\nimWidth=64\nimHeight=48\nframeRate=0\n");
    EXPECT_CONTAINS(error_of([&] { gtk::read_seqinfo(f); }), f + ":5: frameRate must be");
}

void test_seqinfo_broken_line(void **state)
{
    (void)state;
    const std::string p =
        write_file("s4/seqinfo.ini", "[Sequence]\nseqLength=10\nimWidth=640\nthis line is not INI\nimHeight=480\n");
    const std::string e = error_of([&] { gtk::read_seqinfo(p); });
    EXPECT_CONTAINS(e, p + ":4: malformed INI line 'this line is not INI'");
    const std::string q = write_file("s4b/seqinfo.ini", "[Sequence\nseqLength=10\n");
    EXPECT_CONTAINS(error_of([&] { gtk::read_seqinfo(q); }), q + ":1: malformed INI line");
    const std::string r =
        write_file("s4c/seqinfo.ini", "[Sequence]\nname=" + std::string(500, 'a') + "\nseqLength=10\n");
    EXPECT_STR(error_of([&] { gtk::read_seqinfo(r); }), r + ":2: line too long for an INI file");
}

// ---- numbers ----------------------------------------------------------------

// parse_integer clamps to +-1e18 on every path, also a 19-digit integer that
// fits a long long (0.2 returned 7777777777770777700 as it was: only its
// floating-point path clamped; found by fuzzing).
void test_parse_integer(void **state)
{
    (void)state;
    const struct {
        const char *text;
        long long value;
    } good[] = {
        {"12", 12},
        {"-7", -7},
        {"+3", 3},
        {"-0", 0},
        {"12.0", 12},
        {"1.2e1", 12},
        {"999999999999999999", 999999999999999999LL}, // just inside: exact
        {"1000000000000000000", 1000000000000000000LL},
        {"1000000000000000001", 1000000000000000000LL},
        {"7777777777770777700", 1000000000000000000LL},
        {"-7777777777770777700", -1000000000000000000LL},
        {"9223372036854775807", 1000000000000000000LL},
        {"-9223372036854775808", -1000000000000000000LL},
        {"99999999999999999999", 1000000000000000000LL}, // beyond a long long
        {"1e30", 1000000000000000000LL},
        {"-1e30", -1000000000000000000LL},
    };
    for (const auto &g : good) {
        long long n = 0;
        if (!gtk::parse_integer(g.text, n))
            fail_msg("parse_integer('%s') refused it", g.text);
        if (n != g.value)
            fail_msg("parse_integer('%s') = %lld, expected %lld", g.text, n, g.value);
        double v = 0.0;
        assert_true(gtk::parse_number(g.text, v)); // an integer is a number
    }
    for (const char *bad : {"", "1.5", "abc", "nan", "inf", "+-1", "0x10", "1 2", "12,"}) {
        long long n = 42;
        if (gtk::parse_integer(bad, n))
            fail_msg("parse_integer('%s') accepted it as %lld", bad, n);
        assert_true(n == 42);
    }
}

// A literal beyond double's range is +-inf or +-0 by its magnitude, also
// with an exponent near the largest long long (0.2 added the exponent to the
// digit count and overflowed: "1e9223372036854775807" became 0, undefined
// behaviour; found by fuzzing).
void test_parse_number_huge_exponent(void **state)
{
    (void)state;
    const double inf = HUGE_VAL;
    const struct {
        const char *text;
        double value;
    } cases[] = {
        {"1e400", inf},
        {"-1e400", -inf},
        {"1e-400", 0.0},
        {"1e9223372036854775807", inf},
        {"12e9223372036854775807", inf},
        {"-12e+9223372036854775807", -inf},
        {"1e99999999999999999999", inf}, // the exponent beyond a long long
        {"0.001e-9223372036854775807", 0.0},
        {".0001e-9223372036854775806", 0.0},
        {"1e-9223372036854775808", 0.0},
        {"-1e-99999999999999999999", -0.0},
    };
    for (const auto &c : cases) {
        double v = 42.0;
        if (!gtk::parse_number(c.text, v))
            fail_msg("parse_number('%s') refused it", c.text);
        if (!(v == c.value && std::signbit(v) == std::signbit(c.value)))
            fail_msg("parse_number('%s') = %g, expected %g", c.text, v, c.value);
    }
}

// ---- det.txt ----------------------------------------------------------------

void test_det_good(void **state)
{
    (void)state;
    const std::string p = write_file("good/det.txt", "# frame,id,x,y,w,h,conf\n"
                                                     "1,-1,10.5,20,30,40,0.9,-1,-1,-1\n"
                                                     "\n"
                                                     "1, -1, 100, 200, 50.25, 60, 0.5\r\n"
                                                     "   \n"
                                                     "3,-1,-5,-6,20,30,1,-1,-1,-1\n" // partly outside: kept
                                                     "3,-1,630,470,20,30,0,-1,-1,-1\n"
                                                     "3.0,-1,1,2,3,4,0.25\n"  // integral frame
                                                     "4 ,-1,1e1,2E1,+3,4,.5,extra,fields\n");
    const gtk::DetFile d = gtk::read_detections(p, seq_640x480(10));
    assert_int_equal(d.warnings.size(), 0);
    assert_int_equal(d.rows.size(), 6);
    assert_int_equal(d.frames_with_dets, 3);
    assert_int_equal(d.max_per_frame, 3);
    const int frames[] = {1, 1, 3, 3, 3, 4};
    const int lines[] = {2, 4, 6, 7, 8, 9};
    for (int i = 0; i < 6; i++) {
        assert_int_equal(d.rows[i].frame, frames[i]);
        assert_int_equal(d.rows[i].line, lines[i]);
        assert_int_equal(d.rows[i].det.class_id, 0);
    }
    assert_true(d.rows[0].det.x == 10.5f && d.rows[0].det.y == 20.0f && d.rows[0].det.w == 30.0f &&
                d.rows[0].det.h == 40.0f && d.rows[0].det.confidence == 0.9f);
    assert_true(d.rows[1].det.w == 50.25f && d.rows[1].det.confidence == 0.5f);
    assert_true(d.rows[2].det.x == -5.0f && d.rows[2].det.y == -6.0f);
    assert_true(d.rows[5].det.x == 10.0f && d.rows[5].det.y == 20.0f && d.rows[5].det.w == 3.0f &&
                d.rows[5].det.confidence == 0.5f);

    // one element per frame with detections: frame 2 and 5..10 have none
    const auto frames_v = gtk::by_frame(d, 10);
    assert_int_equal(frames_v.size(), 3);
    assert_int_equal(frames_v[0].frame, 1);
    assert_int_equal(frames_v[0].dets.size(), 2);
    assert_int_equal(frames_v[1].frame, 3);
    assert_int_equal(frames_v[1].dets.size(), 3);
    assert_int_equal(frames_v[2].frame, 4);
    assert_int_equal(frames_v[2].dets.size(), 1);
    assert_true(frames_v[0].dets[1].x == 100.0f && frames_v[1].dets[2].x == 1.0f);
    // a seqinfo.ini that claims 2e9 frames costs nothing for a short det.txt
    assert_int_equal(gtk::by_frame(d, 2000000000).size(), 3);
    assert_int_equal(gtk::by_frame(d, 0).size(), 3); // no limit
    const auto prefix = gtk::by_frame(d, 2);        // a prefix drops the rest (frame 2 is empty)
    assert_int_equal(prefix.size(), 1);
    assert_int_equal(prefix[0].frame, 1);
    assert_int_equal(prefix[0].dets.size(), 2);
    assert_int_equal(gtk::by_frame(d, 3).size(), 2);
}

// A seqinfo.ini may claim 2^31 - 1 frames and a det.txt hold rows that far
// out: reading and grouping them costs memory for the rows, not for the
// frame numbers (0.2's by_frame made a vector per frame up to the last one
// with a detection, ~48 GB for a row at frame 2e9; found by fuzzing).
void test_det_far_frames(void **state)
{
    (void)state;
    const std::string s = write_file("far/seqinfo.ini", "[Sequence]\nseqLength=2147483647\nimWidth=640\nimHeight=480\n");
    const std::string p = write_file("far/det.txt", "1,-1,10,20,30,40,0.9\n"
                                                    "2000000000,-1,1,2,3,4,0.5\n"
                                                    "2147483647,-1,9,9,9,9,0.75\n"
                                                    "2000000000,-1,5,6,7,8,0.25\n");
    struct rusage before, after;
    assert_int_equal(getrusage(RUSAGE_SELF, &before), 0);
    const auto t0 = std::chrono::steady_clock::now();
    const gtk::SeqInfo seq = gtk::read_seqinfo(s);
    assert_int_equal(seq.seq_length, 2147483647);
    const gtk::DetFile d = gtk::read_detections(p, seq);
    assert_int_equal(d.rows.size(), 4);
    assert_int_equal(d.frames_with_dets, 3);
    assert_int_equal(d.max_per_frame, 2);
    const auto f = gtk::by_frame(d, seq.seq_length);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    assert_int_equal(getrusage(RUSAGE_SELF, &after), 0);
    assert_int_equal(f.size(), 3);
    assert_int_equal(f[0].frame, 1);
    assert_int_equal(f[0].dets.size(), 1);
    assert_true(f[0].dets[0].x == 10.0f);
    assert_int_equal(f[1].frame, 2000000000);
    assert_int_equal(f[1].dets.size(), 2); // sorted stably: file order within the frame
    assert_true(f[1].dets[0].x == 1.0f && f[1].dets[1].x == 5.0f);
    assert_int_equal(f[2].frame, 2147483647);
    assert_true(f[2].dets.size() == 1 && f[2].dets[0].confidence == 0.75f);
    // ru_maxrss is in KiB on Linux: far below the 48 GB of a vector per frame
    const long grown_kib = after.ru_maxrss - before.ru_maxrss;
    if (grown_kib >= 50 * 1024)
        fail_msg("reading 4 rows grew the peak memory by %ld KiB", grown_kib);
    if (seconds >= 10.0)
        fail_msg("reading 4 rows took %.1f s", seconds);
    // the limits still apply to far frames
    assert_int_equal(gtk::by_frame(d, 2000000000).size(), 2);
    assert_int_equal(gtk::by_frame(d, 1999999999).size(), 1);
    assert_int_equal(gtk::by_frame(d, 0).size(), 3);
}

void test_det_fatal_fields(void **state)
{
    (void)state;
    const gtk::SeqInfo seq = seq_640x480(10);
    const std::string a = write_file("f1.txt", "1,-1,1,2,3,4,0.5\n\n1,-1,1,2,3,4\n");
    EXPECT_STR(error_of([&] { gtk::read_detections(a, seq); }),
               a + ":3: expected at least 7 comma-separated fields (frame,id,x,y,w,h,conf), found 6");
    const std::string b = write_file("f2.txt", "1 -1 1 2 3 4 0.5\n");
    EXPECT_CONTAINS(error_of([&] { gtk::read_detections(b, seq); }), b + ":1: expected at least 7");
    const std::string c = write_file("f3.txt", "1,-1,1,2,3,4,0.5\n2,-1,12px,2,3,4,0.5\n");
    EXPECT_STR(error_of([&] { gtk::read_detections(c, seq); }), c + ":2: field 3 (x) is not a number: '12px'");
    const std::string e = write_file("f4.txt", "1,-1,1,2,3,4,\n");
    EXPECT_STR(error_of([&] { gtk::read_detections(e, seq); }), e + ":1: field 7 (conf) is not a number: ''");
    const std::string f = write_file("f5.txt", "1,-1,1,2,3,4,0.5\n1,x,1,2,3,4,0.5\n");
    EXPECT_CONTAINS(error_of([&] { gtk::read_detections(f, seq); }), f + ":2: field 2 (id)");
    const std::string g = write_file("f6.txt", "1,-1,1,2,3,4,0.5\n1,-1,1,2,3,4,0,5\n1,-1,1;2,3,4,5,6\n");
    EXPECT_CONTAINS(error_of([&] { gtk::read_detections(g, seq); }), g + ":3: field 3 (x) is not a number: '1;2'");
    const std::string h = write_file("f7.txt", "1,-1,1,2,3,4,0.5\n1,-1,1,2,3,4,++1\n");
    EXPECT_CONTAINS(error_of([&] { gtk::read_detections(h, seq); }), h + ":2: field 7 (conf)");
}

void test_det_fatal_frame(void **state)
{
    (void)state;
    const gtk::SeqInfo seq = seq_640x480(10);
    const std::string a = write_file("ff1.txt", "1,-1,1,2,3,4,0.5\n2.5,-1,1,2,3,4,0.5\n");
    EXPECT_STR(error_of([&] { gtk::read_detections(a, seq); }), a + ":2: frame '2.5' is not an integer");
    const std::string b = write_file("ff2.txt", "1,-1,1,2,3,4,0.5\n\n0,-1,1,2,3,4,0.5\n");
    EXPECT_STR(error_of([&] { gtk::read_detections(b, seq); }),
               b + ":3: frame 0 is before the first frame (MOTChallenge frames start at 1)");
    const std::string c = write_file("ff3.txt", "-3,-1,1,2,3,4,0.5\n");
    EXPECT_CONTAINS(error_of([&] { gtk::read_detections(c, seq); }), c + ":1: frame -3 is before");
    const std::string d = write_file("ff4.txt", "nan,-1,1,2,3,4,0.5\n");
    EXPECT_STR(error_of([&] { gtk::read_detections(d, seq); }), d + ":1: frame 'nan' is not an integer");
    EXPECT_CONTAINS(error_of([&] { gtk::read_detections(g_dir + "/none.txt", seq); }),
                    g_dir + "/none.txt: cannot open");
}

void test_det_beyond_sequence(void **state)
{
    (void)state;
    const std::string p = write_file("w1.txt", "1,-1,1,2,3,4,0.5\n"
                                               "11,-1,1,2,3,4,0.5\n"
                                               "5,-1,1,2,3,4,0.5\n"
                                               "12,-1,nan,2,3,4,0.5\n" // beyond wins over NaN
                                               "99999999999999,-1,1,2,3,4,0.5\n");
    const gtk::DetFile d = gtk::read_detections(p, seq_640x480(10));
    assert_int_equal(d.rows.size(), 2);
    assert_int_equal(d.warnings.size(), 1);
    EXPECT_STR(d.warnings[0], p + ": skipped 3 boxes in frames after seqLength 10 (first at line 2)");
}

void test_det_non_finite(void **state)
{
    (void)state;
    const std::string p = write_file("w2.txt", "1,-1,1,2,3,4,0.5\n"
                                               "1,-1,nan,2,3,4,0.5\n"
                                               "1,-1,1,inf,3,4,0.5\n"
                                               "2,-1,1,2,3,4,0.5\n"
                                               "2,-1,1,2,-INF,4,0.5\n"
                                               "2,-1,1,2,3,1e39,0.5\n"  // beyond float: infinite
                                               "2,-1,1,2,3,4,NaN\n"
                                               "2,-1,1e-400,2,3,4,0.5\n"); // underflow: 0, kept
    const gtk::DetFile d = gtk::read_detections(p, seq_640x480(10));
    assert_int_equal(d.rows.size(), 3);
    assert_true(d.rows[2].det.x == 0.0f);
    assert_int_equal(d.warnings.size(), 1);
    EXPECT_STR(d.warnings[0], p + ": skipped 5 boxes with NaN or infinite values (first at line 2)");
}

void test_det_non_positive_size(void **state)
{
    (void)state;
    const std::string p = write_file("w3.txt", "1,-1,1,2,3,4,0.5\n"
                                               "1,-1,1,2,0,4,0.5\n"
                                               "1,-1,1,2,3,-4,0.5\n"
                                               "1,-1,1,2,-0,4,0.5\n");
    const gtk::DetFile d = gtk::read_detections(p, seq_640x480(10));
    assert_int_equal(d.rows.size(), 1);
    assert_int_equal(d.warnings.size(), 1);
    EXPECT_STR(d.warnings[0], p + ": skipped 3 boxes with zero or negative width or height (first at line 2)");
}

void test_det_outside_image(void **state)
{
    (void)state;
    const std::string p = write_file("w4.txt", "1,-1,1,2,3,4,0.5\n"
                                               "1,-1,-10,2,10,4,0.5\n"  // x + w <= 0
                                               "1,-1,1,-20,3,20,0.5\n"  // y + h <= 0
                                               "1,-1,640,2,3,4,0.5\n"   // x >= width
                                               "1,-1,1,480,3,4,0.5\n"   // y >= height
                                               "1,-1,-10,-10,11,11,0.5\n" // partly outside: kept
                                               "1,-1,639,479,50,50,0.5\n"); // kept
    const gtk::DetFile d = gtk::read_detections(p, seq_640x480(10));
    assert_int_equal(d.rows.size(), 3);
    assert_int_equal(d.rows[1].line, 6);
    assert_int_equal(d.rows[2].line, 7);
    assert_int_equal(d.warnings.size(), 1);
    EXPECT_STR(d.warnings[0], p + ": skipped 4 boxes entirely outside the 640x480 image (first at line 2)");
    // without an image size only the negative side can be checked
    gtk::SeqInfo open = seq_640x480(10);
    open.width = open.height = 0;
    const gtk::DetFile e = gtk::read_detections(p, open);
    assert_int_equal(e.rows.size(), 5);
}

void test_det_confidence_range(void **state)
{
    (void)state;
    const std::string p = write_file("w5.txt", "1,-1,1,2,3,4,0.5\n"
                                               "1,-1,1,2,3,4,1.5\n"
                                               "1,-1,1,2,3,4,-0.25\n"
                                               "1,-1,1,2,3,4,1\n"
                                               "1,-1,1,2,3,4,0\n"
                                               "1,-1,1,2,3,4,2.3092\n");
    const gtk::DetFile d = gtk::read_detections(p, seq_640x480(10));
    assert_int_equal(d.rows.size(), 6); // all kept, values unchanged
    assert_true(d.rows[1].det.confidence == 1.5f && d.rows[2].det.confidence == -0.25f);
    assert_int_equal(d.warnings.size(), 1);
    EXPECT_STR(d.warnings[0],
               p + ": kept 3 boxes with confidence outside [0,1] (first at line 2): scores on the detector's own "
                   "scale, which the tracker reads by score_scale (0, the default: relative to their running "
                   "score_quantile)");
}

void test_det_sorting(void **state)
{
    (void)state;
    const std::string p = write_file("w6.txt", "2,-1,1,2,3,4,0.1\n"
                                               "2,-1,1,2,3,4,0.2\n"
                                               "1,-1,1,2,3,4,0.3\n" // first offending line
                                               "3,-1,1,2,3,4,0.4\n"
                                               "1,-1,1,2,3,4,0.5\n"
                                               "2,-1,1,2,3,4,0.6\n");
    const gtk::DetFile d = gtk::read_detections(p, seq_640x480(10));
    assert_int_equal(d.rows.size(), 6);
    assert_int_equal(d.warnings.size(), 1);
    EXPECT_STR(d.warnings[0], p + ": frames are not in increasing order (first at line 3: frame 1 after frame 2); "
                                  "rows were sorted by frame");
    // stable: within a frame the file order is kept
    const int frames[] = {1, 1, 2, 2, 2, 3};
    const int lines[] = {3, 5, 1, 2, 6, 4};
    for (int i = 0; i < 6; i++) {
        assert_int_equal(d.rows[i].frame, frames[i]);
        assert_int_equal(d.rows[i].line, lines[i]);
    }
    assert_int_equal(d.frames_with_dets, 3);
    assert_int_equal(d.max_per_frame, 3);
    const auto f = gtk::by_frame(d, 3);
    assert_true(f.size() == 3 && f[1].frame == 2 && f[1].dets.size() == 3);
    assert_true(f[1].dets[0].confidence == 0.1f && f[1].dets[1].confidence == 0.2f &&
                f[1].dets[2].confidence == 0.6f);
}

// Several kinds at once: one message each, in the documented order.
void test_det_aggregated(void **state)
{
    (void)state;
    std::string content = "1,-1,1,2,3,4,0.5\n";
    for (int i = 0; i < 50; i++)
        content += "1,-1,nan,2,3,4,0.5\n";
    content += "20,-1,1,2,3,4,0.5\n"; // line 52
    content += "1,-1,1,2,0,4,0.5\n";  // line 53
    const std::string p = write_file("w7.txt", content);
    const gtk::DetFile d = gtk::read_detections(p, seq_640x480(10));
    assert_int_equal(d.rows.size(), 1);
    assert_int_equal(d.warnings.size(), 3);
    EXPECT_STR(d.warnings[0], p + ": skipped 1 box in frames after seqLength 10 (first at line 52)");
    EXPECT_STR(d.warnings[1], p + ": skipped 50 boxes with NaN or infinite values (first at line 2)");
    EXPECT_STR(d.warnings[2], p + ": skipped 1 box with zero or negative width or height (first at line 53)");
}

void test_det_no_detections(void **state)
{
    (void)state;
    const gtk::SeqInfo seq = seq_640x480(10);
    const std::string e = write_file("n1.txt", "");
    EXPECT_STR(error_of([&] { gtk::read_detections(e, seq); }), e + ": no detections (no data lines)");
    const std::string c = write_file("n2.txt", "# only a comment\n\n");
    EXPECT_STR(error_of([&] { gtk::read_detections(c, seq); }), c + ": no detections (no data lines)");
    const std::string s = write_file("n3.txt", "1,-1,nan,2,3,4,0.5\n30,-1,1,2,3,4,0.5\n");
    const std::string msg = error_of([&] { gtk::read_detections(s, seq); });
    EXPECT_STR(msg, s + ": no detections (every row was skipped: skipped 1 box in frames after seqLength 10 "
                        "(first at line 2); skipped 1 box with NaN or infinite values (first at line 1))");
}

// A locale with a decimal comma must not change how numbers are read or written.
void test_locale_independent(void **state)
{
    (void)state;
    const char *names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8", "fr_FR.utf8"};
    const char *set = nullptr;
    for (const char *n : names)
        if ((set = std::setlocale(LC_NUMERIC, n)) != nullptr)
            break;
    if (!set) {
        skip(); // no decimal-comma locale installed
        return;
    }
    const std::string p = write_file("loc.txt", "1,-1,1.5,2.25,3,4,0.5\n");
    const gtk::DetFile d = gtk::read_detections(p, seq_640x480(10));
    {
        gtk::ResultsWriter w(g_dir + "/loc-res.txt");
        w.write(1, 1, 1.5f, 2.25f, 3, 4, 0.5f);
        w.commit();
    }
    std::setlocale(LC_NUMERIC, "C");
    assert_true(d.rows[0].det.x == 1.5f && d.rows[0].det.y == 2.25f);
    EXPECT_STR(read_file(g_dir + "/loc-res.txt"), "1,1,1.50,2.25,3.00,4.00,0.500,-1,-1,-1\n");
}

// ---- results ------------------------------------------------------------------

void test_results_format(void **state)
{
    (void)state;
    const std::string p = g_dir + "/res/deep/MOT17-02.txt"; // parent does not exist yet
    {
        gtk::ResultsWriter w(p);
        EXPECT_STR(w.partial_path(), p + ".partial");
        w.write(1, 7, 10.0f, 20.5f, 30.25f, 40.125f, 0.9f);
        w.write(1, 12, -3.004f, 0.0f, 1.0f, 1234.5678f, 1.0f);
        gentrack_track t{};
        t.id = 4294967295u;
        t.x = -0.001f; // rounds to 0.00, printed without a sign
        t.y = 1.005f;
        t.w = 5.0f;
        t.h = 6.0f;
        t.confidence = 0.12345f;
        w.write(2, t);
        assert_int_equal(w.rows(), 3);
        assert_true(fs::exists(p + ".partial"));
        assert_false(fs::exists(p));
        w.commit();
        assert_true(w.committed());
        assert_false(fs::exists(p + ".partial"));
        EXPECT_CONTAINS(error_of([&] { w.write(3, 1, 1, 1, 1, 1, 1); }), p + ": write after commit()");
        EXPECT_CONTAINS(error_of([&] { w.commit(); }), p + ": commit() called again");
    }
    EXPECT_STR(read_file(p), "1,7,10.00,20.50,30.25,40.12,0.900,-1,-1,-1\n"
                             "1,12,-3.00,0.00,1.00,1234.57,1.000,-1,-1,-1\n"
                             "2,4294967295,0.00,1.00,5.00,6.00,0.123,-1,-1,-1\n");
}

void test_results_not_committed(void **state)
{
    (void)state;
    const std::string p = g_dir + "/res/uncommitted.txt";
    {
        gtk::ResultsWriter w(p);
        w.write(1, 1, 1, 2, 3, 4, 0.5f);
        assert_true(fs::exists(p + ".partial"));
    }
    assert_false(fs::exists(p));
    assert_false(fs::exists(p + ".partial"));

    // an exception while writing: no final file, no .partial
    try {
        gtk::ResultsWriter w(p);
        w.write(1, 1, 1, 2, 3, 4, 0.5f);
        w.write(2, 1, std::nanf(""), 2, 3, 4, 0.5f);
        fail_msg("a non-finite box was written");
    } catch (const gtk::ToolError &e) {
        EXPECT_STR(e.what(), p + ": frame 2, id 1: refusing to write a non-finite box");
    }
    assert_false(fs::exists(p));
    assert_false(fs::exists(p + ".partial"));

    // an older complete file stays untouched until the new one is committed
    const std::string old = write_file("res/old.txt", "old\n");
    {
        gtk::ResultsWriter w(old);
        w.write(1, 1, 1, 2, 3, 4, 0.5f);
        EXPECT_STR(read_file(old), "old\n");
    }
    EXPECT_STR(read_file(old), "old\n");
    {
        gtk::ResultsWriter w(old);
        w.commit(); // an empty result is a valid result
    }
    EXPECT_STR(read_file(old), "");
}

void test_results_errors(void **state)
{
    (void)state;
    // parent is a regular file: cannot create the directory
    const std::string file = write_file("res/plain", "x");
    const std::string p = file + "/out.txt";
    EXPECT_CONTAINS(error_of([&] { gtk::ResultsWriter w(p); }), p + ": cannot create directory");
    // target is a directory: rename fails, the .partial is removed
    const std::string dir = g_dir + "/res/isdir";
    fs::create_directories(dir + "/child");
    {
        gtk::ResultsWriter w(dir);
        w.write(1, 1, 1, 2, 3, 4, 0.5f);
        EXPECT_CONTAINS(error_of([&] { w.commit(); }), dir + ": cannot rename " + dir + ".partial");
        assert_false(fs::exists(dir + ".partial"));
    }
    assert_true(fs::is_directory(dir));
    EXPECT_STR(error_of([&] { gtk::ResultsWriter w(""); }), "results file: the path is empty");
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_seqinfo_good),
        cmocka_unit_test(test_seqinfo_defaults),
        cmocka_unit_test(test_seqinfo_missing_file),
        cmocka_unit_test(test_seqinfo_missing_key),
        cmocka_unit_test(test_seqinfo_non_numeric),
        cmocka_unit_test(test_seqinfo_non_positive),
        cmocka_unit_test(test_seqinfo_broken_line),
        cmocka_unit_test(test_parse_integer),
        cmocka_unit_test(test_parse_number_huge_exponent),
        cmocka_unit_test(test_det_good),
        cmocka_unit_test(test_det_far_frames),
        cmocka_unit_test(test_det_fatal_fields),
        cmocka_unit_test(test_det_fatal_frame),
        cmocka_unit_test(test_det_beyond_sequence),
        cmocka_unit_test(test_det_non_finite),
        cmocka_unit_test(test_det_non_positive_size),
        cmocka_unit_test(test_det_outside_image),
        cmocka_unit_test(test_det_confidence_range),
        cmocka_unit_test(test_det_sorting),
        cmocka_unit_test(test_det_aggregated),
        cmocka_unit_test(test_det_no_detections),
        cmocka_unit_test(test_locale_independent),
        cmocka_unit_test(test_results_format),
        cmocka_unit_test(test_results_not_committed),
        cmocka_unit_test(test_results_errors),
    };
    return cmocka_run_group_tests(tests, group_setup, group_teardown);
}
