// Tests of the scene simulator (tools/scene_sim.hpp): determinism, people
// counts of the presets, ground-truth validity, the detector model,
// occluders, entries and exits, the motion model, the files it writes, the
// rendered images, and the moving camera with its motion files.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <unistd.h>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "scene_sim.hpp"

extern "C" {
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
}

namespace fs = std::filesystem;

namespace {

// ---- helpers -------------------------------------------------------------------

double iou(double ax, double ay, double aw, double ah, double bx, double by, double bw, double bh)
{
    const double x0 = std::max(ax, bx), y0 = std::max(ay, by);
    const double x1 = std::min(ax + aw, bx + bw), y1 = std::min(ay + ah, by + bh);
    const double i = std::max(0.0, x1 - x0) * std::max(0.0, y1 - y0);
    const double u = aw * ah + bw * bh - i;
    return u > 0 ? i / u : 0.0;
}

double iou(const gtk::Truth &t, const gentrack_detection &d)
{
    return iou(t.x, t.y, t.w, t.h, d.x, d.y, d.w, d.h);
}

std::vector<gtk::Scene::Frame> run(const gtk::SimParams &p, uint64_t seed, int frames)
{
    gtk::Scene s(p, seed);
    std::vector<gtk::Scene::Frame> out;
    for (int f = 0; f < frames; f++)
        out.push_back(s.step());
    return out;
}

bool same_frames(const std::vector<gtk::Scene::Frame> &a, const std::vector<gtk::Scene::Frame> &b)
{
    if (a.size() != b.size())
        return false;
    for (size_t f = 0; f < a.size(); f++) {
        const auto &x = a[f], &y = b[f];
        if (x.index != y.index || x.truth.size() != y.truth.size() || x.dets.size() != y.dets.size() ||
            x.det_truth != y.det_truth)
            return false;
        for (size_t i = 0; i < x.truth.size(); i++) {
            const gtk::Truth &s = x.truth[i], &t = y.truth[i];
            if (s.id != t.id || s.group != t.group || s.x != t.x || s.y != t.y || s.w != t.w || s.h != t.h ||
                s.visibility != t.visibility)
                return false;
        }
        for (size_t i = 0; i < x.dets.size(); i++) {
            const gentrack_detection &s = x.dets[i], &t = y.dets[i];
            if (s.x != t.x || s.y != t.y || s.w != t.w || s.h != t.h || s.confidence != t.confidence ||
                s.class_id != t.class_id)
                return false;
        }
    }
    return true;
}

std::string slurp(const fs::path &p)
{
    std::ifstream f(p, std::ios::binary);
    std::ostringstream s;
    s << f.rdbuf();
    return s.str();
}

// A fresh, empty temporary folder, removed by the destructor.
struct TempDir {
    fs::path path;
    explicit TempDir(const std::string &name)
        : path(fs::temp_directory_path() / ("gentrack_test_sim_" + std::to_string((long)getpid()) + "_" + name))
    {
        fs::remove_all(path);
    }
    ~TempDir()
    {
        std::error_code ec;
        fs::remove_all(path, ec);
    }
};

std::vector<std::vector<std::string>> read_csv(const fs::path &p)
{
    std::vector<std::vector<std::string>> rows;
    std::ifstream f(p);
    std::string line;
    while (std::getline(f, line)) {
        std::vector<std::string> cells;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, ','))
            cells.push_back(c);
        rows.push_back(cells);
    }
    return rows;
}

// does the box touch or cross the image border (within tol pixels)?
bool at_border(const gtk::Truth &t, double W, double H, double tol)
{
    return t.x <= tol || t.y <= tol || t.x + t.w >= W - tol || t.y + t.h >= H - tol;
}

// ---- presets and parameters -----------------------------------------------------------

void test_presets(void **state)
{
    (void)state;
    const std::vector<std::string> names = gtk::preset_names();
    assert_true(names.size() >= 3);
    for (const char *n : {"robot", "street", "crowd", "robot-moving", "street-pan"})
        assert_true(std::find(names.begin(), names.end(), n) != names.end());
    for (const std::string &n : names) {
        const gtk::SimParams p = gtk::preset(n);
        assert_true(p.name == n);
        gtk::validate(p); // does not throw
        // only the moving presets move
        assert_true(gtk::camera_moves(p) == (n == "robot-moving" || n == "street-pan"));
    }
    const gtk::SimParams r = gtk::preset("robot");
    assert_int_equal(r.width, 640);
    assert_int_equal(r.height, 480);
    assert_true(r.fps == 15.0);
    assert_in_range(r.targets, 6, 10);
    assert_in_range(r.occluder_count, 1, 3);
    const gtk::SimParams c = gtk::preset("crowd");
    assert_int_equal(c.width, 1920);
    assert_int_equal(c.height, 1080);
    assert_true(c.fps == 25.0);
    assert_true(c.targets >= 200);
    const gtk::SimParams s = gtk::preset("street");
    assert_int_equal(s.width, 1920);
    assert_true(s.fps == 30.0);
    assert_in_range(s.targets, 30, 50);

    bool threw = false;
    try {
        gtk::preset("mall");
    } catch (const std::invalid_argument &e) {
        threw = true;
        const std::string m = e.what();
        assert_true(m.find("mall") != std::string::npos);
        for (const std::string &n : names)
            assert_true(m.find(n) != std::string::npos);
    }
    assert_true(threw);
}

void test_validate(void **state)
{
    (void)state;
    auto rejects = [](void (*change)(gtk::SimParams &), const char *field) {
        gtk::SimParams p = gtk::preset("robot");
        change(p);
        try {
            gtk::validate(p);
        } catch (const std::invalid_argument &e) {
            return std::string(e.what()).find(field) != std::string::npos;
        }
        return false;
    };
    assert_true(rejects([](gtk::SimParams &p) { p.frames = 0; }, "frames"));
    assert_true(rejects([](gtk::SimParams &p) { p.fps = 0; }, "fps"));
    assert_true(rejects([](gtk::SimParams &p) { p.fps = NAN; }, "fps"));
    assert_true(rejects([](gtk::SimParams &p) { p.width = 0; }, "width"));
    assert_true(rejects([](gtk::SimParams &p) { p.targets = -1; }, "targets"));
    assert_true(rejects([](gtk::SimParams &p) { p.recall = 1.5; }, "recall"));
    assert_true(rejects([](gtk::SimParams &p) { p.far_row = p.horizon - 5; }, "far_row"));
    assert_true(rejects([](gtk::SimParams &p) { p.occluders.push_back({0, 0, -1, 5, gtk::OccluderKind::Pillar}); },
                        "occluders"));
    assert_true(rejects([](gtk::SimParams &p) { p.focal = 0; }, "focal"));
    assert_true(rejects([](gtk::SimParams &p) { p.pan_period = 0; }, "pan_period"));
    assert_true(rejects([](gtk::SimParams &p) { p.cam_speed = NAN; }, "cam_speed"));
    assert_true(rejects([](gtk::SimParams &p) { p.pan_amplitude = 120; }, "pan_amplitude"));
    // occluders are image rectangles: a moving camera refuses them
    assert_true(rejects([](gtk::SimParams &p) { p.cam_speed = 1.0; }, "occluders"));
    assert_true(rejects([](gtk::SimParams &p) {
        p.occluder_count = 0;
        p.occluders.push_back({0, 0, 5, 5, gtk::OccluderKind::Pillar});
        p.pan_rate = 3.0;
    }, "occluders"));
    // the Scene validates too
    gtk::SimParams p = gtk::preset("robot");
    p.frames = 0;
    bool threw = false;
    try {
        gtk::Scene s(p, 1);
    } catch (const std::invalid_argument &) {
        threw = true;
    }
    assert_true(threw);
}

// ---- determinism ------------------------------------------------------------------

void test_determinism_frames(void **state)
{
    (void)state;
    for (const char *name : {"robot", "street"}) {
        const gtk::SimParams p = gtk::preset(name);
        const auto a = run(p, 42, 150), b = run(p, 42, 150), c = run(p, 43, 150);
        assert_true(same_frames(a, b));
        assert_false(same_frames(a, c));
    }
}

void test_determinism_files(void **state)
{
    (void)state;
    TempDir d1("det1"), d2("det2"), d3("det3");
    gtk::SimParams p = gtk::preset("robot");
    p.frames = 120;
    gtk::write_sequence(d1.path.string(), p, 7, false);
    gtk::write_sequence(d2.path.string(), p, 7, false);
    gtk::write_sequence(d3.path.string(), p, 8, false);
    for (const char *f : {"gt/gt.txt", "det/det.txt"}) {
        const std::string a = slurp(d1.path / f), b = slurp(d2.path / f), c = slurp(d3.path / f);
        assert_true(a.size() > 1000);
        assert_true(a == b);
        assert_true(a != c);
    }
}

// ---- people counts ----------------------------------------------------------------

struct Counts {
    double mean;
    size_t min, max;
};

Counts counts(const std::vector<gtk::Scene::Frame> &frames)
{
    Counts c{0.0, (size_t)-1, 0};
    for (const auto &f : frames) {
        c.mean += (double)f.truth.size();
        c.min = std::min(c.min, f.truth.size());
        c.max = std::max(c.max, f.truth.size());
    }
    c.mean /= (double)frames.size();
    return c;
}

void test_counts_robot(void **state)
{
    (void)state;
    for (uint64_t seed = 1; seed <= 3; seed++) {
        const gtk::SimParams p = gtk::preset("robot");
        const Counts c = counts(run(p, seed, p.frames));
        assert_true(c.mean >= 5.0 && c.mean <= 11.0);
        assert_true(c.max <= 20);
        assert_true(c.min >= 1);
    }
}

void test_counts_street(void **state)
{
    (void)state;
    gtk::SimParams p = gtk::preset("street");
    const Counts c = counts(run(p, 3, 300));
    assert_true(c.mean >= 30.0 && c.mean <= 50.0);
    p.targets = 10; // --targets overrides the preset
    const Counts d = counts(run(p, 3, 300));
    assert_true(d.mean >= 6.0 && d.mean <= 14.0);
    p.targets = 0;
    const Counts e = counts(run(p, 3, 50));
    assert_int_equal(e.max, 0);
}

void test_counts_crowd(void **state)
{
    (void)state;
    const gtk::SimParams p = gtk::preset("crowd");
    const Counts c = counts(run(p, 5, 100));
    assert_true(c.max >= 200);
    assert_true(c.mean >= 190.0 && c.mean <= 300.0);
}

// ---- ground truth ----------------------------------------------------------------

void test_truth_valid(void **state)
{
    (void)state;
    for (const char *name : {"robot", "street", "crowd", "robot-moving", "street-pan"}) {
        const gtk::SimParams p = gtk::preset(name);
        const auto frames = run(p, 11, 120);
        size_t partly_outside = 0, rows = 0, occluded = 0;
        for (const auto &f : frames) {
            std::set<int> ids;
            int prev = 0;
            for (const gtk::Truth &t : f.truth) {
                rows++;
                assert_true(ids.insert(t.id).second); // unique per frame
                assert_true(t.id > prev);             // sorted by id
                prev = t.id;
                assert_true(t.id >= 1 && t.group >= 1);
                assert_true(std::isfinite(t.x) && std::isfinite(t.y));
                assert_true(t.w > 0 && t.h > 0 && std::isfinite(t.w) && std::isfinite(t.h));
                assert_true(t.visibility >= 0.0f && t.visibility <= 1.0f);
                // intersects the image
                assert_true(t.x < p.width && t.x + t.w > 0 && t.y < p.height && t.y + t.h > 0);
                // aspect ~0.4
                assert_true(t.w / t.h >= 0.35f && t.w / t.h <= 0.45f);
                // perspective: height proportional to the foot row's distance below the horizon
                const double k = t.h / ((double)t.y + t.h - p.horizon);
                assert_true(k >= p.height_slope * 1.5 / 1.7 * 0.999 && k <= p.height_slope * 1.95 / 1.7 * 1.001);
                if (t.x < 0 || t.y < 0 || t.x + t.w > p.width || t.y + t.h > p.height)
                    partly_outside++;
                if (t.visibility < 0.5f)
                    occluded++;
            }
        }
        printf("%s: %zu rows, %zu partly outside, %zu with visibility < 0.5\n", name, rows, partly_outside, occluded);
        assert_true(partly_outside > 0);
        assert_true(occluded > 0);
        assert_true((double)occluded < 0.6 * (double)rows);
    }
}

// bigger lower in the image: the tallest box among the highest feet is
// smaller than the shortest among the lowest
void test_perspective(void **state)
{
    (void)state;
    const gtk::SimParams p = gtk::preset("street");
    const auto frames = run(p, 2, 30);
    double top_max = 0, bottom_min = 1e9;
    for (const auto &f : frames)
        for (const gtk::Truth &t : f.truth) {
            const double foot = t.y + t.h;
            if (foot < 0.3 * p.height)
                top_max = std::max(top_max, (double)t.h);
            if (foot > 0.8 * p.height)
                bottom_min = std::min(bottom_min, (double)t.h);
        }
    assert_true(top_max > 0 && bottom_min < 1e9);
    assert_true(top_max < bottom_min);
}

// ---- the detector ------------------------------------------------------------------

void test_detections(void **state)
{
    (void)state;
    for (const char *name : {"robot", "street", "crowd", "robot-moving", "street-pan"}) {
        const gtk::SimParams p = gtk::preset(name);
        const auto frames = run(p, 21, 150);
        size_t visible = 0, found = 0, fps = 0, fp_low = 0, fp_high = 0, tp = 0, tp_conf_ok = 0, outside = 0;
        size_t dets = 0;
        for (const auto &f : frames) {
            assert_int_equal(f.dets.size(), f.det_truth.size());
            std::map<int, const gtk::Truth *> by_id;
            for (const gtk::Truth &t : f.truth)
                by_id[t.id] = &t;
            for (const gtk::Truth &t : f.truth) {
                if (t.visibility < 0.7f)
                    continue;
                visible++;
                double best = 0;
                for (const gentrack_detection &d : f.dets)
                    best = std::max(best, iou(t, d));
                if (best > 0.5)
                    found++;
            }
            for (size_t i = 0; i < f.dets.size(); i++) {
                const gentrack_detection &d = f.dets[i];
                dets++;
                assert_true(d.w > 0 && d.h > 0 && std::isfinite(d.x) && std::isfinite(d.y));
                assert_true(d.confidence >= 0.0f && d.confidence <= 1.0f);
                assert_int_equal(d.class_id, 1);
                if (d.x < 0 || d.y < 0 || d.x + d.w > p.width || d.y + d.h > p.height)
                    outside++;
                if (f.det_truth[i] < 0) {
                    fps++;
                    if (d.confidence <= 0.4f)
                        fp_low++;
                    else
                        fp_high++;
                    continue;
                }
                const auto it = by_id.find(f.det_truth[i]);
                assert_true(it != by_id.end());
                const gtk::Truth &t = *it->second;
                assert_true(t.visibility > 0.0f); // an invisible person is never detected
                assert_true(iou(t, d) > 0.2);
                if (t.visibility >= 0.95f && t.h >= 2 * p.min_detect_height) {
                    tp++;
                    if (d.confidence >= 0.6f && d.confidence <= 0.95f)
                        tp_conf_ok++;
                }
            }
        }
        printf("%s: %zu/%zu visible found, %zu fps (%zu low), %zu/%zu conf ok, %zu/%zu outside\n", name, found, visible, fps, fp_low, tp_conf_ok, tp, outside, dets);
        assert_true(visible > 100);
        assert_true((double)found >= 0.8 * (double)visible); // most visible people are detected
        assert_true(found < visible);                         // but not all
        assert_true(fps > 0);
        assert_true(fp_low > 2 * fp_high); // false positives mostly low confidence
        assert_true(fp_high > 0);          // a few high
        assert_true(tp > 50);
        assert_true((double)tp_conf_ok >= 0.9 * (double)tp);
        assert_true(outside > 0 && outside < dets / 2);
    }
}

// detection probability falls with visibility; confidence too
void test_detection_vs_visibility(void **state)
{
    (void)state;
    const gtk::SimParams p = gtk::preset("crowd");
    const auto frames = run(p, 4, 100);
    size_t n_hi = 0, d_hi = 0, n_lo = 0, d_lo = 0;
    double c_hi = 0, c_lo = 0;
    for (const auto &f : frames) {
        std::map<int, double> conf;
        for (size_t i = 0; i < f.dets.size(); i++)
            if (f.det_truth[i] > 0)
                conf[f.det_truth[i]] = f.dets[i].confidence;
        for (const gtk::Truth &t : f.truth) {
            const auto it = conf.find(t.id);
            if (t.visibility >= 0.9f) {
                n_hi++;
                if (it != conf.end()) {
                    d_hi++;
                    c_hi += it->second;
                }
            } else if (t.visibility > 0.05f && t.visibility < 0.4f) {
                n_lo++;
                if (it != conf.end()) {
                    d_lo++;
                    c_lo += it->second;
                }
            } else if (t.visibility == 0.0f) {
                assert_true(it == conf.end());
            }
        }
    }
    assert_true(n_hi > 100 && n_lo > 100 && d_lo > 0);
    assert_true((double)d_lo / n_lo < 0.7 * (double)d_hi / n_hi);
    assert_true(c_lo / d_lo < c_hi / d_hi - 0.1);
}

// ---- occluders ------------------------------------------------------------------------

void test_occluders(void **state)
{
    (void)state;
    gtk::SimParams a = gtk::preset("robot");
    a.occluder_count = 0;
    gtk::SimParams b = a;
    const gtk::Occluder wall{200, 100, 240, 380, gtk::OccluderKind::Wall};
    b.occluders.push_back(wall);
    gtk::Scene sb(b, 5);
    assert_int_equal(sb.occluders().size(), 1);
    assert_true(gtk::Scene(gtk::preset("robot"), 5).occluders().size() >= 1);
    const auto fa = run(a, 5, 300), fb = run(b, 5, 300);
    size_t hidden = 0, behind = 0, clear = 0;
    double sum_a = 0, sum_b = 0;
    for (size_t f = 0; f < fa.size(); f++) {
        // occluders do not change where people walk
        assert_int_equal(fa[f].truth.size(), fb[f].truth.size());
        for (size_t i = 0; i < fa[f].truth.size(); i++) {
            const gtk::Truth &ta = fa[f].truth[i], &tb = fb[f].truth[i];
            assert_int_equal(ta.id, tb.id);
            assert_true(ta.x == tb.x && ta.y == tb.y && ta.w == tb.w && ta.h == tb.h);
            sum_a += ta.visibility;
            sum_b += tb.visibility;
            assert_true(tb.visibility <= ta.visibility + 1e-6f);
            const double ix = std::max(0.0, std::min((double)ta.x + ta.w, (double)wall.x + wall.w) - std::max((double)ta.x, (double)wall.x));
            const double iy = std::max(0.0, std::min((double)ta.y + ta.h, (double)wall.y + wall.h) - std::max((double)ta.y, (double)wall.y));
            const double covered = ix * iy / ((double)ta.w * ta.h);
            if (covered == 0.0) {
                clear++;
                assert_true(tb.visibility == ta.visibility);
            } else {
                behind++;
                // visibility can not exceed the uncovered share
                assert_true(tb.visibility <= 1.0 - covered + 1e-4);
                if (covered > 0.999) {
                    hidden++;
                    assert_true(tb.visibility < 0.0011f);
                }
            }
        }
    }
    assert_true(behind > 50 && clear > 50 && hidden > 0);
    assert_true(sum_b < sum_a - 10.0);
}

// ---- entries, exits, motion -----------------------------------------------------------

struct Track {
    std::vector<int> frames;
    std::vector<gtk::Truth> boxes;
};

std::map<int, Track> tracks(const std::vector<gtk::Scene::Frame> &frames)
{
    std::map<int, Track> t;
    for (const auto &f : frames)
        for (const gtk::Truth &b : f.truth) {
            t[b.id].frames.push_back(f.index);
            t[b.id].boxes.push_back(b);
        }
    return t;
}

void test_enter_leave(void **state)
{
    (void)state;
    for (const char *name : {"robot", "street"}) {
        const gtk::SimParams p = gtk::preset(name);
        const int n = 600;
        const auto frames = run(p, 9, n);
        const auto tr = tracks(frames);
        std::set<int> first;
        for (const gtk::Truth &t : frames[0].truth)
            first.insert(t.id);
        int entered = 0, left = 0;
        for (const auto &kv : tr) {
            const Track &t = kv.second;
            // present in consecutive frames (no teleporting in and out)
            for (size_t i = 1; i < t.frames.size(); i++)
                assert_int_equal(t.frames[i], t.frames[i - 1] + 1);
            const double tol = 0.03 * p.width;
            if (t.frames.front() > 1) {
                entered++;
                assert_true(first.count(kv.first) == 0);
                assert_true(at_border(t.boxes.front(), p.width, p.height, tol)); // enters at a border
            }
            if (t.frames.back() < n) {
                left++;
                assert_true(at_border(t.boxes.back(), p.width, p.height, tol)); // leaves at a border
            }
        }
        assert_true(entered >= 10);
        assert_true(left >= 10);
        // everybody of the first frame has left by the end of a long run... most of them
        int stayed = 0;
        for (int id : first)
            if (tr.at(id).frames.back() == n)
                stayed++;
        assert_true(stayed < (int)first.size());
    }
}

void test_motion(void **state)
{
    (void)state;
    const gtk::SimParams p = gtk::preset("street");
    const auto frames = run(p, 13, 600);
    const auto tr = tracks(frames);
    int stop_and_go = 0, turners = 0, straight = 0;
    std::map<int, std::set<int>> groups;
    for (const auto &kv : tr) {
        const Track &t = kv.second;
        groups[t.boxes[0].group].insert(kv.first);
        const size_t n = t.boxes.size();
        if (n < 60)
            continue;
        // foot points
        std::vector<double> fx(n), fy(n);
        for (size_t i = 0; i < n; i++) {
            fx[i] = t.boxes[i].x + t.boxes[i].w / 2.0;
            fy[i] = t.boxes[i].y + t.boxes[i].h;
        }
        // stops: 10+ frames nearly still, then moving again
        int still = 0;
        bool stopped = false, restarted = false;
        for (size_t i = 1; i < n; i++) {
            const double d = std::hypot(fx[i] - fx[i - 1], fy[i] - fy[i - 1]);
            const double scale = t.boxes[i].h / 1.7; // pixels per metre
            if (d < 0.1 * scale / p.fps)               // < 0.1 m/s
                still++;
            else {
                if (still >= 10)
                    stopped = true;
                if (stopped && d > 0.5 * scale / p.fps)
                    restarted = true;
                still = 0;
            }
        }
        if (restarted)
            stop_and_go++;
        // turns: direction of 20-frame displacements changes by more than 40 degrees
        double lo = 1e9, hi = -1e9, prev = 0;
        bool have = false;
        for (size_t i = 20; i < n; i += 20) {
            const double dx = fx[i] - fx[i - 20], dy = fy[i] - fy[i - 20];
            if (std::hypot(dx, dy) < 0.5 * t.boxes[i].h / 1.7)
                continue; // too slow to have a direction
            double a = std::atan2(dy, dx);
            if (have) // unwrap
                while (a - prev > M_PI)
                    a -= 2 * M_PI;
            if (have)
                while (prev - a > M_PI)
                    a += 2 * M_PI;
            prev = a;
            have = true;
            lo = std::min(lo, a);
            hi = std::max(hi, a);
        }
        if (have && hi - lo > 40.0 * M_PI / 180.0)
            turners++;
        else if (have)
            straight++;
    }
    printf("street: %d stop-and-go, %d turning, %d straight tracks\n", stop_and_go, turners, straight);
    assert_true(stop_and_go >= 1);
    assert_true(turners >= 5);
    assert_true(straight >= 1);
    // groups of 2-4 walking together: members stay close
    int multi = 0;
    for (const auto &g : groups) {
        assert_true(g.second.size() >= 1 && g.second.size() <= 4);
        if (g.second.size() < 2)
            continue;
        multi++;
        const int a = *g.second.begin(), b = *std::next(g.second.begin());
        const Track &ta = tr.at(a), &tb = tr.at(b);
        for (size_t i = 0; i < ta.frames.size(); i++)
            for (size_t j = 0; j < tb.frames.size(); j++)
                if (ta.frames[i] == tb.frames[j]) {
                    const gtk::Truth &x = ta.boxes[i], &y = tb.boxes[j];
                    const double d = std::hypot(x.x + x.w / 2 - y.x - y.w / 2, x.y + x.h - y.y - y.h);
                    const double ppm = std::max(x.h, y.h) / 1.7;
                    assert_true(d < 3.5 * ppm); // within 3.5 m
                }
    }
    printf("street: %d groups of 2-4\n", multi);
    assert_true(multi >= 3);
}

// people walking in opposite directions pass each other (crossings)
void test_crossings(void **state)
{
    (void)state;
    const gtk::SimParams p = gtk::preset("street");
    const auto frames = run(p, 17, 300);
    const auto tr = tracks(frames);
    // horizontal image velocity of a track around frame f (10-frame window)
    auto vx = [&](const Track &t, int f) -> double {
        const int i = f - t.frames.front();
        if (i < 5 || i + 5 >= (int)t.frames.size())
            return 0.0;
        const gtk::Truth &a = t.boxes[(size_t)(i - 5)], &b = t.boxes[(size_t)(i + 5)];
        return ((b.x + b.w / 2) - (a.x + a.w / 2)) / 10.0;
    };
    std::set<std::pair<int, int>> crossing;
    for (const auto &fr : frames)
        for (size_t i = 0; i < fr.truth.size(); i++)
            for (size_t j = i + 1; j < fr.truth.size(); j++) {
                const gtk::Truth &a = fr.truth[i], &b = fr.truth[j];
                if (a.group == b.group || iou(a.x, a.y, a.w, a.h, b.x, b.y, b.w, b.h) < 0.2)
                    continue;
                const double va = vx(tr.at(a.id), fr.index), vb = vx(tr.at(b.id), fr.index);
                const double min_speed = 0.3 * std::min(a.h, b.h) / 1.7 / p.fps; // 0.3 m/s
                if ((va > min_speed && vb < -min_speed) || (va < -min_speed && vb > min_speed))
                    crossing.insert({a.id, b.id});
            }
    printf("street: %zu crossing pairs\n", crossing.size());
    assert_true(crossing.size() >= 5);
}

// set_image_size scales the scene with the height
void test_image_size(void **state)
{
    (void)state;
    gtk::SimParams p = gtk::preset("robot");
    gtk::set_image_size(p, 1280, 960);
    assert_int_equal(p.width, 1280);
    assert_int_equal(p.height, 960);
    gtk::validate(p);
    const auto frames = run(p, 1, 100);
    double hmax = 0;
    for (const auto &f : frames)
        for (const gtk::Truth &t : f.truth) {
            assert_true(t.x < 1280 && t.y < 960);
            hmax = std::max(hmax, (double)t.h);
        }
    assert_true(hmax > 480); // people scale with the image
}

// ---- files ----------------------------------------------------------------------------

void test_files(void **state)
{
    (void)state;
    TempDir d("files");
    gtk::SimParams p = gtk::preset("street");
    p.frames = 60;
    const gtk::SequenceSummary s = gtk::write_sequence(d.path.string(), p, 3, false);
    assert_int_equal(s.frames, 60);
    assert_true(s.people > 30 && s.max_at_once >= 30);

    // seqinfo.ini
    std::map<std::string, std::string> kv;
    std::ifstream ini(d.path / "seqinfo.ini");
    std::string line, section;
    while (std::getline(ini, line)) {
        if (line.empty())
            continue;
        if (line[0] == '[') {
            section = line;
            continue;
        }
        const size_t eq = line.find('=');
        assert_true(eq != std::string::npos);
        kv[line.substr(0, eq)] = line.substr(eq + 1);
    }
    assert_true(section == "[Sequence]");
    assert_true(kv["name"] == d.path.filename().string());
    assert_true(kv["imDir"] == "img1");
    assert_true(kv["frameRate"] == "30");
    assert_true(kv["seqLength"] == "60");
    assert_true(kv["imWidth"] == "1920");
    assert_true(kv["imHeight"] == "1080");
    assert_true(kv["imExt"] == ".jpg");

    // gt.txt: frame,id,x,y,w,h,1,1,visibility
    const auto gt = read_csv(d.path / "gt" / "gt.txt");
    assert_int_equal(gt.size(), s.gt_rows);
    std::set<int> ids;
    std::map<int, std::set<int>> ids_per_frame;
    for (const auto &r : gt) {
        assert_int_equal(r.size(), 9);
        const int f = std::stoi(r[0]), id = std::stoi(r[1]);
        assert_in_range(f, 1, 60);
        assert_true(id >= 1);
        assert_true(ids_per_frame[f].insert(id).second);
        ids.insert(id);
        assert_true(std::stod(r[4]) > 0 && std::stod(r[5]) > 0);
        assert_true(r[6] == "1" && r[7] == "1");
        const double v = std::stod(r[8]);
        assert_true(v >= 0.0 && v <= 1.0);
    }
    assert_int_equal(ids.size(), s.people);
    // det.txt: frame,-1,x,y,w,h,conf,-1,-1,-1
    const auto det = read_csv(d.path / "det" / "det.txt");
    assert_int_equal(det.size(), s.detections);
    for (const auto &r : det) {
        assert_int_equal(r.size(), 10);
        assert_in_range(std::stoi(r[0]), 1, 60);
        assert_true(r[1] == "-1" && r[7] == "-1" && r[8] == "-1" && r[9] == "-1");
        assert_true(std::stod(r[4]) > 0 && std::stod(r[5]) > 0);
        const double c = std::stod(r[6]);
        assert_true(c >= 0.0 && c <= 1.0);
    }
    // the same as the frames of a Scene (to the printed precision)
    const auto frames = run(p, 3, 60);
    size_t row = 0;
    for (const auto &f : frames)
        for (const gtk::Truth &t : f.truth) {
            const auto &r = gt[row++];
            assert_int_equal(std::stoi(r[0]), f.index);
            assert_int_equal(std::stoi(r[1]), t.id);
            assert_true(std::fabs(std::stod(r[2]) - t.x) < 0.006);
            assert_true(std::fabs(std::stod(r[5]) - t.h) < 0.006);
            assert_true(std::fabs(std::stod(r[8]) - t.visibility) < 0.00006);
        }
    assert_true(!fs::exists(d.path / "img1") || fs::is_empty(d.path / "img1"));

    // an unwritable place gives a runtime_error naming it
    bool threw = false;
    try {
        gtk::write_sequence((d.path / "seqinfo.ini" / "sub").string(), p, 3, false);
    } catch (const std::runtime_error &e) {
        threw = std::string(e.what()).find("seqinfo.ini") != std::string::npos;
    }
    assert_true(threw);
}

void test_images(void **state)
{
    (void)state;
    TempDir d("img"), plain("plain");
    gtk::SimParams p = gtk::preset("robot");
    p.frames = 5;
    gtk::write_sequence(d.path.string(), p, 2, true);
    gtk::write_sequence(plain.path.string(), p, 2, false);
    for (int f = 1; f <= 5; f++) {
        char name[16];
        std::snprintf(name, sizeof name, "%06d.jpg", f);
        const cv::Mat img = cv::imread((d.path / "img1" / name).string());
        assert_false(img.empty());
        assert_int_equal(img.cols, 640);
        assert_int_equal(img.rows, 480);
        assert_int_equal(img.channels(), 3);
    }
    assert_false(fs::exists(d.path / "img1" / "000006.jpg"));
    size_t n = 0;
    for (const auto &e : fs::directory_iterator(d.path / "img1")) {
        (void)e;
        n++;
    }
    assert_int_equal(n, 5);
    // rendering changes neither the truth nor the detections
    assert_true(slurp(d.path / "gt" / "gt.txt") == slurp(plain.path / "gt" / "gt.txt"));
    assert_true(slurp(d.path / "det" / "det.txt") == slurp(plain.path / "det" / "det.txt"));
}

void test_render(void **state)
{
    (void)state;
    gtk::SimParams p = gtk::preset("robot");
    p.occluders.push_back({20, 300, 60, 100, gtk::OccluderKind::Wall});
    gtk::Scene s(p, 3);
    s.step();
    cv::Mat a, a2, b;
    s.render(a);
    s.render(a2);
    assert_int_equal(a.cols, 640);
    assert_int_equal(a.rows, 480);
    assert_int_equal(a.type(), CV_8UC3);
    assert_true(cv::norm(a, a2, cv::NORM_INF) == 0); // rendering is repeatable
    gtk::Scene::Frame f;
    for (int i = 0; i < 10; i++)
        f = s.step();
    s.render(b);
    assert_true(cv::norm(a, b, cv::NORM_L1) > 0); // people moved
    // occluders are drawn on top: their pixels never change
    for (const gtk::Occluder &o : s.occluders()) {
        const cv::Rect r = cv::Rect((int)o.x, (int)o.y, (int)o.w, (int)o.h) & cv::Rect(0, 0, 640, 480);
        assert_false(r.empty());
        assert_true(cv::norm(a(r), b(r), cv::NORM_INF) == 0);
    }
    // fully visible people are textured: their torso is not flat, and two
    // people look different
    std::vector<cv::Scalar> means;
    for (const gtk::Truth &t : f.truth) {
        if (t.visibility < 0.99f || t.h < 80)
            continue;
        const cv::Rect torso((int)(t.x + 0.3 * t.w), (int)(t.y + 0.25 * t.h), (int)(0.4 * t.w), (int)(0.25 * t.h));
        cv::Scalar mean, sd;
        cv::meanStdDev(b(torso & cv::Rect(0, 0, 640, 480)), mean, sd);
        means.push_back(mean);
        assert_true(sd[0] + sd[1] + sd[2] > 5.0);
    }
    assert_true(means.size() >= 1);
    if (means.size() >= 2)
        assert_true(cv::norm(means[0] - means[1]) > 1.0);
}

// ---- the moving camera ----------------------------------------------------------------

struct Motion {
    std::vector<gtk::Mat3> h;    // per frame, from cmc.txt (index 0: frame 1)
    std::vector<gtk::Affine> a;  // from cmc_affine.txt
};

// Reads cmc.txt and cmc_affine.txt, checking their layout: one line per
// frame, in order, 10 and 7 numbers.
Motion read_motion(const fs::path &dir, int frames)
{
    Motion m;
    const auto h = read_csv(dir / "cmc.txt"), a = read_csv(dir / "cmc_affine.txt");
    assert_int_equal(h.size(), (size_t)frames);
    assert_int_equal(a.size(), (size_t)frames);
    for (int f = 1; f <= frames; f++) {
        const auto &rh = h[(size_t)(f - 1)], &ra = a[(size_t)(f - 1)];
        assert_int_equal(rh.size(), 10);
        assert_int_equal(ra.size(), 7);
        assert_true(rh[0] == std::to_string(f) && ra[0] == std::to_string(f));
        gtk::Mat3 hm{};
        gtk::Affine am{};
        for (size_t i = 0; i < 9; i++) {
            size_t used = 0;
            hm[i] = std::stod(rh[i + 1], &used);
            assert_int_equal(used, rh[i + 1].size());
            assert_true(std::isfinite(hm[i]));
        }
        for (size_t i = 0; i < 6; i++) {
            size_t used = 0;
            am[i] = std::stod(ra[i + 1], &used);
            assert_int_equal(used, ra[i + 1].size());
            assert_true(std::isfinite(am[i]));
        }
        assert_true(hm[8] == 1.0);
        m.h.push_back(hm);
        m.a.push_back(am);
    }
    return m;
}

void map_h(const gtk::Mat3 &h, double x, double y, double &xo, double &yo)
{
    const double w = h[6] * x + h[7] * y + h[8];
    xo = (h[0] * x + h[1] * y + h[2]) / w;
    yo = (h[3] * x + h[4] * y + h[5]) / w;
}

bool is_identity(const gtk::Mat3 &h) { return h == gtk::Mat3{1, 0, 0, 0, 1, 0, 0, 0, 1}; }

// a small deterministic generator for the tests' random points
struct TestRng {
    uint64_t s;
    double uniform()
    {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        return (double)(s >> 11) * (1.0 / 9007199254740992.0);
    }
};

void test_moving_determinism(void **state)
{
    (void)state;
    for (const char *name : {"robot-moving", "street-pan"}) {
        gtk::SimParams p = gtk::preset(name);
        const auto a = run(p, 42, 100), b = run(p, 42, 100), c = run(p, 43, 100);
        assert_true(same_frames(a, b));
        assert_false(same_frames(a, c));
        p.frames = 80;
        TempDir d1("mv1"), d2("mv2"), d3("mv3");
        gtk::write_sequence(d1.path.string(), p, 7, false);
        gtk::write_sequence(d2.path.string(), p, 7, false);
        gtk::write_sequence(d3.path.string(), p, 8, false);
        for (const char *f : {"gt/gt.txt", "det/det.txt", "cmc.txt", "cmc_affine.txt"}) {
            const std::string x = slurp(d1.path / f), y = slurp(d2.path / f), z = slurp(d3.path / f);
            assert_true(x.size() > 1000);
            assert_true(x == y);
            assert_true(x != z); // the shake depends on the seed
        }
    }
}

// cmc.txt and cmc_affine.txt: one line per frame; identity for frame 1 and
// for a still camera; the homography of the API
void test_cmc_files(void **state)
{
    (void)state;
    TempDir d("cmc"), still("cmc_still");
    gtk::SimParams p = gtk::preset("robot-moving");
    p.frames = 50;
    gtk::write_sequence(d.path.string(), p, 3, false);
    const Motion m = read_motion(d.path, 50);
    assert_true(slurp(d.path / "cmc.txt").rfind("1,1,0,0,0,1,0,0,0,1\n", 0) == 0);
    assert_true(slurp(d.path / "cmc_affine.txt").rfind("1,1,0,0,0,1,0\n", 0) == 0);
    for (int f = 2; f <= 50; f++)
        assert_false(is_identity(m.h[(size_t)(f - 1)]));
    // the same as the API's homographies between the Scene's poses
    gtk::Scene s(p, 3);
    s.step();
    gtk::CameraPose prev = s.camera();
    for (int f = 2; f <= 50; f++) {
        s.step();
        const gtk::Mat3 h = gtk::ground_homography(p, prev, s.camera());
        const gtk::Affine a = gtk::affine_fit(p, h);
        for (size_t i = 0; i < 9; i++)
            assert_true(h[i] == m.h[(size_t)(f - 1)][i]); // written exactly
        for (size_t i = 0; i < 6; i++)
            assert_true(a[i] == m.a[(size_t)(f - 1)][i]);
        prev = s.camera();
    }
    // the affine is the least-squares fit to the homography over a 32 x 24
    // grid of pixel-cell centres (all showing the ground here)
    {
        const gtk::Mat3 &h = m.h[10];
        cv::Mat A(32 * 24, 3, CV_64F), bx(32 * 24, 1, CV_64F), by(32 * 24, 1, CV_64F);
        int r = 0;
        for (int j = 0; j < 24; j++)
            for (int i = 0; i < 32; i++, r++) {
                const double x = (i + 0.5) * p.width / 32, y = (j + 0.5) * p.height / 24;
                double xo, yo;
                map_h(h, x, y, xo, yo);
                A.at<double>(r, 0) = x;
                A.at<double>(r, 1) = y;
                A.at<double>(r, 2) = 1.0;
                bx.at<double>(r) = xo;
                by.at<double>(r) = yo;
            }
        cv::Mat sx, sy;
        cv::solve(A, bx, sx, cv::DECOMP_SVD);
        cv::solve(A, by, sy, cv::DECOMP_SVD);
        const gtk::Affine &a = m.a[10];
        for (int i = 0; i < 3; i++) {
            const double tol = i == 2 ? 1e-6 : 1e-9;
            assert_true(std::fabs(a[(size_t)i] - sx.at<double>(i)) < tol);
            assert_true(std::fabs(a[(size_t)(3 + i)] - sy.at<double>(i)) < tol);
        }
    }
    // a pose to itself: identity
    const gtk::Mat3 id = gtk::ground_homography(p, prev, prev);
    for (size_t i = 0; i < 9; i++)
        assert_true(std::fabs(id[i] - (i % 4 == 0 ? 1.0 : 0.0)) < 1e-12);

    gtk::SimParams q = gtk::preset("robot");
    q.frames = 40;
    gtk::write_sequence(still.path.string(), q, 3, false);
    const Motion n = read_motion(still.path, 40);
    for (size_t f = 0; f < 40; f++) {
        assert_true(is_identity(n.h[f]));
        assert_true(n.a[f] == (gtk::Affine{1, 0, 0, 0, 1, 0}));
    }
}

// The key property: the written transform takes a static ground point's
// projection in frame f-1 to its projection in frame f (the homography
// exactly, the affine closely), and the camera really moves.
void test_cmc_ground_points(void **state)
{
    (void)state;
    for (const char *name : {"robot-moving", "street-pan"}) {
        gtk::SimParams p = gtk::preset(name);
        const int frames = (int)std::lround(p.pan_period * p.fps) + 30; // a whole sweep
        p.frames = frames;
        TempDir d("cmcpts");
        gtk::write_sequence(d.path.string(), p, 5, false);
        const Motion m = read_motion(d.path, frames);
        gtk::Scene s(p, 5);
        s.step();
        TestRng rng{99};
        double err_h = 0, err_a = 0, sum_a = 0, sum_d = 0, yaw_lo = 1e9, yaw_hi = -1e9;
        size_t n = 0;
        for (int f = 2; f <= frames; f++) {
            // random static ground points seen in frame f-1
            std::vector<std::array<double, 4>> pts; // X, Z, u, v in frame f-1
            for (int k = 0; k < 20; k++) {
                const double u = rng.uniform() * p.width, v = rng.uniform() * p.height;
                double X, Z, u2, v2;
                assert_true(s.ground_point(u, v, X, Z));
                assert_true(s.project(X, Z, u2, v2));
                assert_true(std::fabs(u2 - u) < 1e-7 && std::fabs(v2 - v) < 1e-7);
                pts.push_back({X, Z, u, v});
            }
            s.step();
            const gtk::CameraPose c = s.camera();
            yaw_lo = std::min(yaw_lo, c.yaw);
            yaw_hi = std::max(yaw_hi, c.yaw);
            const gtk::Mat3 &h = m.h[(size_t)(f - 1)];
            const gtk::Affine &a = m.a[(size_t)(f - 1)];
            for (const auto &q : pts) {
                double u, v, hu, hv;
                if (!s.project(q[0], q[1], u, v))
                    continue;
                map_h(h, q[2], q[3], hu, hv);
                err_h = std::max(err_h, std::hypot(hu - u, hv - v));
                const double au = a[0] * q[2] + a[1] * q[3] + a[2], av = a[3] * q[2] + a[4] * q[3] + a[5];
                const double ea = std::hypot(au - u, av - v);
                err_a = std::max(err_a, ea);
                sum_a += ea;
                sum_d += std::hypot(u - q[2], v - q[3]);
                n++;
            }
        }
        const gtk::CameraPose end = s.camera();
        const double travelled = std::hypot(end.x, end.z), seconds = (frames - 1) / p.fps;
        printf("%s: %zu points, homography error at most %.2g px, affine error mean %.3f px, at most %.2f px; "
               "static points move %.2f px/frame; camera %.2f m in %.1f s, yaw %.1f..%.1f deg\n",
               name, n, err_h, sum_a / n, err_a, sum_d / n, travelled, seconds, yaw_lo * 180 / M_PI,
               yaw_hi * 180 / M_PI);
        assert_true(n > 0.95 * 20 * (frames - 1));
        assert_true(err_h < 1e-6);             // exact, to the printed precision
        // an approximation: panning a camera that looks down bends the image
        // motion (its bottom turns faster than its top), and driving forward
        // spreads it by depth, which no affine follows
        assert_true(sum_a / n < 0.25 * sum_d / n && err_a < 10.0);
        assert_true(sum_d / n > 3.0);          // several pixels per frame
        // the camera pans by tens of degrees and the robot drives at its speed
        assert_true(yaw_hi - yaw_lo > 1.5 * p.pan_amplitude * M_PI / 180.0);
        assert_true(std::fabs(travelled - p.cam_speed * seconds * 0.98) < 0.03 * p.cam_speed * seconds + 1e-9);
    }
}

// Ground truth with a moving camera: valid boxes in perspective, people who
// stand still follow the homography exactly, people out of view keep their
// id when the camera turns back, and driving forward makes boxes grow.
void test_moving_truth(void **state)
{
    (void)state;
    for (const char *name : {"robot-moving", "street-pan"}) {
        gtk::SimParams p = gtk::preset(name);
        size_t still = 0, rows = 0, returned = 0;
        double growth = 0;
        size_t pairs = 0;
        double mean_count = 0;
        for (uint64_t seed = 1; seed <= 3; seed++) {
            TempDir d("mvtruth");
            gtk::write_sequence(d.path.string(), p, seed, false);
            const Motion m = read_motion(d.path, p.frames);
            const auto frames = run(p, seed, p.frames);
            std::map<int, gtk::Truth> last;
            std::map<int, int> last_frame;
            for (const auto &f : frames) {
                mean_count += (double)f.truth.size() / (3.0 * p.frames);
                for (const gtk::Truth &t : f.truth) {
                    rows++;
                    assert_true(t.w > 0 && t.h > 0 && std::isfinite(t.x) && std::isfinite(t.y));
                    assert_true(t.x < p.width && t.x + t.w > 0 && t.y < p.height && t.y + t.h > 0);
                    assert_true(t.w / t.h >= 0.35f && t.w / t.h <= 0.45f);
                    const double k = t.h / ((double)t.y + t.h - p.horizon);
                    assert_true(k >= p.height_slope * 1.5 / 1.7 * 0.999 && k <= p.height_slope * 1.95 / 1.7 * 1.001);
                    const auto it = last.find(t.id);
                    if (it != last.end() && last_frame[t.id] == f.index - 1) {
                        const gtk::Truth &o = it->second;
                        double fx, fy;
                        map_h(m.h[(size_t)(f.index - 1)], o.x + o.w / 2.0, (double)o.y + o.h, fx, fy);
                        if (std::hypot(fx - (t.x + t.w / 2.0), fy - ((double)t.y + t.h)) < 0.01)
                            still++;
                        growth += std::log(t.h / o.h);
                        pairs++;
                    } else if (it != last.end()) {
                        returned++; // back in view after a gap, with its id
                    }
                    last[t.id] = t;
                    last_frame[t.id] = f.index;
                }
            }
        }
        printf("%s: %zu rows (%.1f people per frame), %zu still pairs, %zu returns, box growth %.4f per frame\n",
               name, rows, mean_count, still, returned, growth / pairs);
        assert_true(still >= 20);
        assert_true(returned >= 1);
        assert_true(mean_count > 0.6 * p.targets && mean_count < 1.4 * p.targets);
        if (p.cam_speed > 0)
            assert_true(growth / pairs > 0.003); // boxes grow as the camera approaches
    }
}

// Rendered frames: the ground has corners, it moves as the homography says,
// and optical flow on it recovers the homography (what the demo's --cmc does).
void test_moving_render(void **state)
{
    (void)state;
    for (const char *name : {"robot-moving", "street-pan"}) {
        gtk::SimParams p = gtk::preset(name);
        gtk::Scene s(p, 3);
        gtk::Scene::Frame f0;
        for (int i = 0; i < 20; i++)
            f0 = s.step();
        cv::Mat a, b;
        s.render(a);
        const gtk::CameraPose c0 = s.camera();
        const gtk::Scene::Frame f1 = s.step();
        s.render(b);
        const gtk::Mat3 h = gtk::ground_homography(p, c0, s.camera());
        // the background: away from people in either frame
        cv::Mat mask(p.height, p.width, CV_8U, cv::Scalar(255));
        for (const gtk::Scene::Frame *f : {(const gtk::Scene::Frame *)&f0, &f1})
            for (const gtk::Truth &t : f->truth)
                cv::rectangle(mask, cv::Rect((int)t.x - 6, (int)t.y - 6, (int)t.w + 12, (int)t.h + 12), cv::Scalar(0),
                              cv::FILLED);
        cv::Mat ga, gb;
        cv::cvtColor(a, ga, cv::COLOR_BGR2GRAY);
        cv::cvtColor(b, gb, cv::COLOR_BGR2GRAY);
        std::vector<cv::Point2f> corners;
        cv::goodFeaturesToTrack(ga, corners, 400, 0.01, 8, mask);
        // the homography in pixel-index coordinates (pixel centres at integers)
        const cv::Mat hc = (cv::Mat_<double>(3, 3) << h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7], h[8]);
        const cv::Mat t_in = (cv::Mat_<double>(3, 3) << 1, 0, 0.5, 0, 1, 0.5, 0, 0, 1);
        const cv::Mat t_out = (cv::Mat_<double>(3, 3) << 1, 0, -0.5, 0, 1, -0.5, 0, 0, 1);
        const cv::Mat hi = t_out * hc * t_in;
        cv::Mat warped, valid;
        cv::warpPerspective(ga, warped, hi, ga.size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
        cv::warpPerspective(cv::Mat(ga.size(), CV_8U, cv::Scalar(255)), valid, hi, ga.size(), cv::INTER_NEAREST,
                            cv::BORDER_CONSTANT, cv::Scalar(0));
        cv::Mat m2 = mask & valid;
        cv::erode(m2, m2, cv::Mat(), cv::Point(-1, -1), 2);
        cv::Mat dw, ds;
        cv::absdiff(warped, gb, dw);
        cv::absdiff(ga, gb, ds);
        const double diff_warped = cv::mean(dw, m2)[0], diff_still = cv::mean(ds, m2)[0];
        // optical flow on the corners, a RANSAC homography: close to the truth
        std::vector<cv::Point2f> moved;
        std::vector<uchar> ok;
        std::vector<float> err;
        cv::calcOpticalFlowPyrLK(ga, gb, corners, moved, ok, err, cv::Size(21, 21), 3);
        std::vector<cv::Point2f> pa, pb;
        for (size_t i = 0; i < corners.size(); i++)
            if (ok[i]) {
                pa.push_back(corners[i]);
                pb.push_back(moved[i]);
            }
        const cv::Mat est = cv::findHomography(pa, pb, cv::RANSAC, 1.0);
        assert_false(est.empty());
        const cv::Mat ec = t_in * est * t_out; // back to the files' coordinates
        double est_err = 0;
        int n = 0;
        for (int y = 20; y < p.height; y += 40)
            for (int x = 20; x < p.width; x += 40) {
                double hx, hy;
                map_h(h, x, y, hx, hy);
                const cv::Mat q = ec * (cv::Mat_<double>(3, 1) << x, y, 1.0);
                est_err += std::hypot(q.at<double>(0) / q.at<double>(2) - hx, q.at<double>(1) / q.at<double>(2) - hy);
                n++;
            }
        est_err /= n;
        printf("%s: %zu corners off people, %zu tracked; background difference %.1f still, %.1f after the "
               "homography; flow estimate off by %.3f px on average\n",
               name, corners.size(), pa.size(), diff_still, diff_warped, est_err);
        assert_true(corners.size() >= 150);
        assert_true(diff_warped < 0.4 * diff_still);
        assert_true(est_err < 0.5);
    }
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_presets),
        cmocka_unit_test(test_validate),
        cmocka_unit_test(test_determinism_frames),
        cmocka_unit_test(test_determinism_files),
        cmocka_unit_test(test_counts_robot),
        cmocka_unit_test(test_counts_street),
        cmocka_unit_test(test_counts_crowd),
        cmocka_unit_test(test_truth_valid),
        cmocka_unit_test(test_perspective),
        cmocka_unit_test(test_detections),
        cmocka_unit_test(test_detection_vs_visibility),
        cmocka_unit_test(test_occluders),
        cmocka_unit_test(test_enter_leave),
        cmocka_unit_test(test_motion),
        cmocka_unit_test(test_crossings),
        cmocka_unit_test(test_image_size),
        cmocka_unit_test(test_files),
        cmocka_unit_test(test_images),
        cmocka_unit_test(test_render),
        cmocka_unit_test(test_moving_determinism),
        cmocka_unit_test(test_cmc_files),
        cmocka_unit_test(test_cmc_ground_points),
        cmocka_unit_test(test_moving_truth),
        cmocka_unit_test(test_moving_render),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
