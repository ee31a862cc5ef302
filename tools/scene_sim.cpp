// The scene simulator behind gentrack-sim (see scene_sim.hpp for the model).
#include "scene_sim.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <set>
#include <stdexcept>
#include <system_error>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace gtk {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRefHeight = 1.7;   // metres: the person height_slope refers to
constexpr double kMinHeight = 1.5;   // person heights are clamped to this range
constexpr double kMaxHeight = 1.95;
constexpr double kMinDepth = 0.1;    // metres: nearer (or behind) a moving camera nothing is seen
constexpr double kLingerSeconds = 4.0;   // a moving camera: a person out of view is kept this long
constexpr double kPatienceMoving = 8.0;  // a moving camera: seconds for a new person to come into view

// ---- random numbers -----------------------------------------------------------

uint64_t splitmix_mix(uint64_t z)
{
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

// splitmix64 with our own uniform, normal and Poisson draws, so the streams
// are the same with every compiler and standard library.
class Rng {
public:
    Rng(uint64_t seed, uint64_t stream) : s_(splitmix_mix(seed ^ splitmix_mix(stream * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull))) {}

    uint64_t next()
    {
        s_ += 0x9E3779B97F4A7C15ull;
        return splitmix_mix(s_);
    }
    // [0, 1)
    double uniform() { return (double)(next() >> 11) * (1.0 / 9007199254740992.0); }
    double uniform(double a, double b) { return a + (b - a) * uniform(); }
    // 0 .. n-1 (n >= 1)
    int below(int n) { return (int)(((next() >> 32) * (uint64_t)n) >> 32); }
    bool chance(double p) { return uniform() < p; }
    // Box-Muller; one normal per call (no cached second value).
    double normal()
    {
        const double u1 = 1.0 - uniform(); // (0, 1]
        const double u2 = uniform();
        return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
    }
    int poisson(double lambda)
    {
        if (!(lambda > 0.0))
            return 0;
        if (lambda > 40.0) {
            const double v = std::floor(lambda + std::sqrt(lambda) * normal() + 0.5);
            return v < 0.0 ? 0 : (int)v;
        }
        const double limit = std::exp(-lambda);
        int k = 0;
        double p = uniform();
        while (p > limit) {
            k++;
            p *= uniform();
        }
        return k;
    }

private:
    uint64_t s_;
};

enum : uint64_t {
    kStreamLayout = 1, kStreamMotion = 2, kStreamLook = 3, kStreamDetect = 4, kStreamTexture = 5, kStreamCamera = 6
};

double clampd(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }
double wrap_angle(double a) { return std::remainder(a, 2.0 * kPi); }
// probability of at least one event of a Poisson process of `rate` per
// second in one frame
double per_frame(double rate, double fps) { return 1.0 - std::exp(-rate / fps); }

// ---- people and groups --------------------------------------------------------------

struct Look {
    cv::Vec3b shirt1, shirt2, pants, skin, hair, shoes;
    double angle;    // stripe direction, radians
    double period;   // stripe period as a fraction of the box width
    double duty;     // share of shirt1 in a period
    int pattern;     // 0 stripes, 1 checks, 2 two-tone split
};

struct Person {
    int id = 0;
    double height_m = kRefHeight;
    double aspect = 0.4;
    double off_f = 0.0, off_l = 0.0;   // place in the group, metres (forward, left)
    double wob_f = 0.0, wob_l = 0.0;   // slow wobble around it
    double X = 0.0, Z = 1.0;           // ground position, metres (right, depth)
    double phase = 0.0;                // gait cycles
    double speed = 0.0;
    int age = 0;                       // frames since spawning
    bool seen = false;                 // box has intersected the image
    int miss_run = 0;                  // frames the detector still misses it
    int out = 0;                       // a moving camera: frames out of view since last seen
    Look look{};
};

struct Group {
    int id = 0;
    double X = 0.0, Z = 1.0;
    double heading = 0.0;              // radians in the ground plane, 0 = +X
    double speed = 0.0, base_speed = 1.3, pref_speed = 1.3;
    double dev = 0.0, dev_target = 0.0; // heading deviation from the goal direction
    double gX = 0.0, gZ = 1.0;         // goal
    int stop_left = 0;                 // frames still standing
    std::vector<Person> members;
};

enum Side { kLeft = 0, kRight, kTop, kBottom, kSides };

struct Box {
    double x, y, w, h;
};

// Area of the union of rectangles (x0, y0, x1, y1), by vertical slabs.
double union_area(const std::vector<std::array<double, 4>> &rs)
{
    if (rs.empty())
        return 0.0;
    std::vector<double> xs;
    xs.reserve(rs.size() * 2);
    for (const auto &r : rs) {
        xs.push_back(r[0]);
        xs.push_back(r[2]);
    }
    std::sort(xs.begin(), xs.end());
    xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
    std::vector<std::pair<double, double>> iv;
    double area = 0.0;
    for (size_t k = 0; k + 1 < xs.size(); k++) {
        const double a = xs[k], b = xs[k + 1];
        iv.clear();
        for (const auto &r : rs)
            if (r[0] <= a && r[2] >= b)
                iv.emplace_back(r[1], r[3]);
        if (iv.empty())
            continue;
        std::sort(iv.begin(), iv.end());
        double len = 0.0, lo = iv[0].first, hi = iv[0].second;
        for (size_t i = 1; i < iv.size(); i++) {
            if (iv[i].first > hi) {
                len += hi - lo;
                lo = iv[i].first;
                hi = iv[i].second;
            } else if (iv[i].second > hi) {
                hi = iv[i].second;
            }
        }
        len += hi - lo;
        area += len * (b - a);
    }
    return area;
}

cv::Vec3b hsv_to_bgr(double h, double s, double v)
{
    h = std::fmod(h, 360.0);
    if (h < 0)
        h += 360.0;
    const double c = v * s;
    const double x = c * (1.0 - std::fabs(std::fmod(h / 60.0, 2.0) - 1.0));
    const double m = v - c;
    double r, g, b;
    if (h < 60) { r = c; g = x; b = 0; }
    else if (h < 120) { r = x; g = c; b = 0; }
    else if (h < 180) { r = 0; g = c; b = x; }
    else if (h < 240) { r = 0; g = x; b = c; }
    else if (h < 300) { r = x; g = 0; b = c; }
    else { r = c; g = 0; b = x; }
    auto q = [&](double t) { return (uchar)clampd(std::floor((t + m) * 255.0 + 0.5), 0, 255); };
    return cv::Vec3b(q(b), q(g), q(r));
}

cv::Vec3b scale_colour(const cv::Vec3b &c, double f)
{
    return cv::Vec3b((uchar)clampd(c[0] * f, 0, 255), (uchar)clampd(c[1] * f, 0, 255),
                     (uchar)clampd(c[2] * f, 0, 255));
}

cv::Scalar scalar(const cv::Vec3b &c) { return cv::Scalar(c[0], c[1], c[2]); }

Look random_look(Rng &r)
{
    Look L;
    const double h1 = r.uniform(0, 360);
    const double v1 = r.uniform(0.35, 0.95);
    L.shirt1 = hsv_to_bgr(h1, r.uniform(0.35, 0.95), v1);
    L.shirt2 = hsv_to_bgr(h1 + r.uniform(90, 270), r.uniform(0.15, 0.9),
                          v1 > 0.6 ? r.uniform(0.12, 0.4) : r.uniform(0.7, 0.98));
    if (r.chance(0.6))
        L.pants = hsv_to_bgr(r.uniform(200, 235), r.uniform(0.1, 0.6), r.uniform(0.12, 0.45));
    else
        L.pants = hsv_to_bgr(r.uniform(0, 360), r.uniform(0.1, 0.7), r.uniform(0.2, 0.8));
    static const uchar skins[6][3] = {{190, 210, 240}, {150, 180, 225}, {120, 155, 200},
                                      {90, 120, 170}, {60, 85, 130}, {45, 60, 95}};
    const int s = r.below(6);
    L.skin = cv::Vec3b(skins[s][0], skins[s][1], skins[s][2]);
    static const uchar hairs[5][3] = {{20, 20, 25}, {25, 45, 70}, {40, 80, 130}, {150, 150, 160}, {60, 110, 170}};
    const int hh = r.below(5);
    L.hair = cv::Vec3b(hairs[hh][0], hairs[hh][1], hairs[hh][2]);
    const double sv = r.uniform(0.1, 0.35);
    L.shoes = hsv_to_bgr(r.uniform(0, 360), 0.2, sv);
    L.angle = r.uniform(0, kPi);
    L.period = r.uniform(0.15, 0.45);
    L.duty = r.uniform(0.3, 0.7);
    const double p = r.uniform();
    L.pattern = p < 0.55 ? 0 : (p < 0.8 ? 1 : 2);
    return L;
}

// ---- formatting (locale independent) ---------------------------------------------

void put_int(std::string &s, long long v)
{
    char buf[32];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, res.ptr);
}

void put_fixed(std::string &s, double v, int prec)
{
    const double scale = std::pow(10.0, prec);
    v = std::round(v * scale) / scale;
    if (v == 0.0)
        v = 0.0; // no "-0.00"
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::fixed, prec);
    s.append(buf, res.ptr);
}

// the shortest decimal form that reads back as the same double
void put_double(std::string &s, double v)
{
    if (v == 0.0)
        v = 0.0; // no "-0"
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    s.append(buf, res.ptr);
}

std::string join(const std::vector<std::string> &v)
{
    std::string s;
    for (size_t i = 0; i < v.size(); i++)
        s += (i ? ", " : "") + v[i];
    return s;
}

} // namespace

// ---- presets ----------------------------------------------------------------------

std::vector<std::string> preset_names() { return {"street", "robot", "crowd", "robot-moving", "street-pan"}; }

SimParams preset(const std::string &name)
{
    SimParams p; // the defaults are the street preset
    if (name == "street")
        return p;
    if (name == "robot") {
        p.name = "robot";
        p.width = 640;
        p.height = 480;
        p.fps = 15.0;
        p.frames = 300;
        p.targets = 8;
        p.horizon = 40.0;       // camera at ~2.8 m tilted down
        p.height_slope = 0.6;
        p.far_row = 160.0;      // ~72 px tall at the far edge, ~265 px at the bottom row
        p.near_row = 520.0;     // feet below the image close to the robot
        p.speed_mean = 1.2;
        p.group_fraction = 0.15;
        p.turn_rate = 0.2;
        p.stop_rate = 0.04;
        p.occluder_count = 2;
        p.recall = 0.93;
        p.box_noise = 0.035;
        p.fp_per_frame = 0.4;
        p.miss_run_rate = 0.008;
        p.min_detect_height = 30.0;
        return p;
    }
    if (name == "crowd") {
        p.name = "crowd";
        p.fps = 25.0;
        p.frames = 500;
        p.targets = 240;
        p.horizon = -600.0;     // high camera looking down: 45-130 px people
        p.height_slope = 0.075;
        p.far_row = 0.0;
        p.near_row = 1260.0;
        p.speed_mean = 1.0;
        p.group_fraction = 0.35;
        p.turn_rate = 0.2;
        p.stop_rate = 0.05;
        p.stop_seconds = 3.0;
        p.occluder_count = 6;
        p.recall = 0.9;
        p.box_noise = 0.05;
        p.fp_per_frame = 4.0;
        p.fp_high_fraction = 0.1;
        p.miss_run_rate = 0.01;
        p.min_detect_height = 30.0;
        return p;
    }
    if (name == "robot-moving") {
        // the robot's people from a camera 2.8 m up a mast on a robot that
        // drives at 1 m/s and sweeps its view: static ground moves about
        // 11.5 pixels per frame on average, up to ~38
        p = preset("robot");
        p.name = name;
        p.focal = 550.0;        // 60 degrees across 640 pixels
        p.horizon = -60.0;      // looking down: the ground fills the image, 2.9-26 m away
        p.height_slope = 0.6;   // camera 2.83 m up
        p.far_row = 0.0;        // people leave at the top as they walk away
        p.near_row = 700.0;
        p.occluder_count = 0;   // occluders are image rectangles: none with a moving camera
        p.cam_speed = 1.0;
        p.pan_amplitude = 20.0; // +-20 degrees every 6 s: up to 20.9 deg/s
        p.pan_period = 6.0;
        p.shake = 0.25;
        return p;
    }
    if (name == "street-pan") {
        // the street from a camera on a pole that pans to and fro: static
        // ground moves about 6.5 pixels per frame on average, up to ~22
        p.name = name;
        p.occluder_count = 0;
        p.pan_amplitude = 20.0; // +-20 degrees every 10 s: up to 12.6 deg/s
        p.pan_period = 10.0;
        p.shake = 0.1;
        return p;
    }
    throw std::invalid_argument("unknown preset '" + name + "' (valid: " + join(preset_names()) + ")");
}

void set_image_size(SimParams &p, int width, int height)
{
    const double sx = (double)width / p.width, sy = (double)height / p.height;
    p.horizon *= sy;
    p.far_row *= sy;
    p.near_row *= sy;
    p.min_detect_height *= sy;
    if (camera_moves(p))
        p.focal *= sy;
    for (Occluder &o : p.occluders) {
        o.x = (float)(o.x * sx);
        o.w = (float)(o.w * sx);
        o.y = (float)(o.y * sy);
        o.h = (float)(o.h * sy);
    }
    p.width = width;
    p.height = height;
}

void validate(const SimParams &p)
{
    auto bad = [](const std::string &what) { throw std::invalid_argument(what); };
    auto in = [&](const char *field, double v, double lo, double hi) {
        if (!std::isfinite(v) || v < lo || v > hi) {
            std::string s = std::string(field) + " must be in [";
            put_fixed(s, lo, lo == std::floor(lo) ? 0 : 3);
            s += ", ";
            put_fixed(s, hi, hi == std::floor(hi) ? 0 : 3);
            s += "] (got ";
            if (std::isfinite(v))
                put_fixed(s, v, v == std::floor(v) ? 0 : 4);
            else
                s += "a non-finite value";
            bad(s + ")");
        }
    };
    in("width", p.width, 16, GENTRACK_IMAGE_LIMIT);
    in("height", p.height, 16, GENTRACK_IMAGE_LIMIT);
    in("frames", p.frames, 1, 10000000);
    in("targets", p.targets, 0, 10000);
    in("fps", p.fps, 0.1, 1000);
    in("height_slope", p.height_slope, 1e-4, 10);
    in("horizon", p.horizon, -1e6, 1e6);
    in("far_row", p.far_row, -1e6, 1e6);
    in("near_row", p.near_row, -1e6, 1e6);
    if (!(p.far_row > p.horizon + 1.0))
        bad("far_row must lie more than 1 pixel below the horizon");
    if (!(p.near_row > p.far_row + 1.0))
        bad("near_row must lie below far_row");
    if (!(p.far_row < p.height) || !(p.near_row > 0))
        bad("the walking area (far_row to near_row) must overlap the image rows");
    in("speed_mean", p.speed_mean, 0.05, 10);
    in("speed_sd", p.speed_sd, 0, 5);
    in("group_fraction", p.group_fraction, 0, 1);
    in("turn_rate", p.turn_rate, 0, 100);
    in("stop_rate", p.stop_rate, 0, 100);
    in("stop_seconds", p.stop_seconds, 0, 3600);
    in("speed_change_rate", p.speed_change_rate, 0, 100);
    in("occluder_count", p.occluder_count, 0, 100);
    for (const Occluder &o : p.occluders)
        if (!std::isfinite(o.x) || !std::isfinite(o.y) || !(o.w > 0) || !(o.h > 0) ||
            !std::isfinite(o.w) || !std::isfinite(o.h))
            bad("occluders: every rectangle needs finite x, y and positive finite w, h");
    in("recall", p.recall, 0, 1);
    in("box_noise", p.box_noise, 0, 1);
    in("fp_per_frame", p.fp_per_frame, 0, 1000);
    in("fp_high_fraction", p.fp_high_fraction, 0, 1);
    in("miss_run_rate", p.miss_run_rate, 0, 1);
    in("min_detect_height", p.min_detect_height, 0, 1e5);
    in("focal", p.focal, 1, 1e6);
    in("cam_speed", p.cam_speed, -50, 50);
    in("pan_rate", p.pan_rate, -360, 360);
    in("pan_amplitude", p.pan_amplitude, 0, 90);
    in("pan_period", p.pan_period, 0.1, 1e6);
    in("shake", p.shake, 0, 10);
    if (camera_moves(p) && (p.occluder_count != 0 || !p.occluders.empty()))
        bad("occluders: they are image rectangles, so a moving camera cannot have any (set occluder_count 0, "
            "no fixed occluders)");
}

bool camera_moves(const SimParams &p)
{
    return p.cam_speed != 0.0 || p.pan_rate != 0.0 || p.pan_amplitude != 0.0 || p.shake != 0.0;
}

// ---- camera geometry -----------------------------------------------------------------

namespace {

Mat3 mul3(const Mat3 &a, const Mat3 &b)
{
    Mat3 c{};
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            c[(size_t)(3 * i + j)] = a[(size_t)(3 * i)] * b[(size_t)j] + a[(size_t)(3 * i + 1)] * b[(size_t)(3 + j)] +
                                     a[(size_t)(3 * i + 2)] * b[(size_t)(6 + j)];
    return c;
}

// the adjugate: the inverse up to a scale (enough for homographies)
Mat3 adj3(const Mat3 &m)
{
    return Mat3{m[4] * m[8] - m[5] * m[7], m[2] * m[7] - m[1] * m[8], m[1] * m[5] - m[2] * m[4],
                m[5] * m[6] - m[3] * m[8], m[0] * m[8] - m[2] * m[6], m[2] * m[3] - m[0] * m[5],
                m[3] * m[7] - m[4] * m[6], m[1] * m[6] - m[0] * m[7], m[0] * m[4] - m[1] * m[3]};
}

// the grid affine_fit and homography_displacement use: image points, and
// whether each shows the ground
void grid_points(const SimParams &p, std::vector<std::array<double, 2>> &pts, std::vector<char> &ground)
{
    constexpr int nx = 32, ny = 24;
    pts.clear();
    ground.clear();
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            const double x = (i + 0.5) * p.width / nx, y = (j + 0.5) * p.height / ny;
            pts.push_back({x, y});
            ground.push_back(y > p.horizon + 1e-6 * std::max(1.0, std::fabs(p.horizon)) ? 1 : 0);
        }
}

bool apply_h(const Mat3 &h, double x, double y, double &xo, double &yo)
{
    const double w = h[6] * x + h[7] * y + h[8];
    if (!(w > 1e-12))
        return false;
    xo = (h[0] * x + h[1] * y + h[2]) / w;
    yo = (h[3] * x + h[4] * y + h[5]) / w;
    return std::isfinite(xo) && std::isfinite(yo);
}

} // namespace

Mat3 ground_to_image(const SimParams &p, const CameraPose &c)
{
    const double F = p.focal, cxi = p.width / 2.0, hz = p.horizon, cam_h = kRefHeight / p.height_slope;
    const double cs = std::cos(c.yaw), sn = std::sin(c.yaw);
    // camera axes on the ground: right r = (cos, -sin), forward f = (sin, cos);
    // depth w = f . (P - C), across = r . (P - C)
    const double fc = sn * c.x + cs * c.z, rc = cs * c.x - sn * c.z;
    return Mat3{F * cs + cxi * sn, -F * sn + cxi * cs, -(F * rc + cxi * fc),
                hz * sn,           hz * cs,            F * cam_h - hz * fc,
                sn,                cs,                 -fc};
}

Mat3 ground_homography(const SimParams &p, const CameraPose &from, const CameraPose &to)
{
    Mat3 h = mul3(ground_to_image(p, to), adj3(ground_to_image(p, from)));
    // h33 is H's denominator at the image's top-left corner: 1 there, unless
    // that corner maps to the horizon (then scale by the largest entry)
    double big = 0.0;
    for (double v : h)
        big = std::fabs(v) > std::fabs(big) ? v : big;
    const bool by_h33 = std::fabs(h[8]) > 1e-9 * std::fabs(big);
    const double s = by_h33 ? h[8] : big;
    for (double &v : h)
        v /= s;
    if (by_h33)
        h[8] = 1.0;
    return h;
}

Affine affine_fit(const SimParams &p, const Mat3 &h)
{
    std::vector<std::array<double, 2>> pts;
    std::vector<char> ground;
    grid_points(p, pts, ground);
    for (int pass = 0; pass < 2; pass++) {
        // normal equations of x' and y' on (x, y, 1), centred for conditioning
        double n = 0, mx = 0, my = 0;
        std::vector<std::array<double, 4>> use;
        for (size_t i = 0; i < pts.size(); i++) {
            double xo, yo;
            if ((pass == 0 && !ground[i]) || !apply_h(h, pts[i][0], pts[i][1], xo, yo))
                continue;
            use.push_back({pts[i][0], pts[i][1], xo, yo});
            n++;
            mx += pts[i][0];
            my += pts[i][1];
        }
        if (use.size() < 6)
            continue;
        mx /= n;
        my /= n;
        double sxx = 0, sxy = 0, syy = 0, sxu = 0, syu = 0, su = 0, sxv = 0, syv = 0, sv = 0;
        for (const auto &q : use) {
            const double x = q[0] - mx, y = q[1] - my;
            sxx += x * x;
            sxy += x * y;
            syy += y * y;
            sxu += x * q[2];
            syu += y * q[2];
            su += q[2];
            sxv += x * q[3];
            syv += y * q[3];
            sv += q[3];
        }
        const double det = sxx * syy - sxy * sxy;
        if (!(std::fabs(det) > 1e-12 * (sxx * syy + 1e-300)))
            continue;
        const double a11 = (sxu * syy - syu * sxy) / det, a12 = (syu * sxx - sxu * sxy) / det;
        const double a21 = (sxv * syy - syv * sxy) / det, a22 = (syv * sxx - sxv * sxy) / det;
        const double a13 = su / n - a11 * mx - a12 * my, a23 = sv / n - a21 * mx - a22 * my;
        return Affine{a11, a12, a13, a21, a22, a23};
    }
    // no usable points: the Jacobian at the image centre
    const double x = p.width / 2.0, y = p.height / 2.0, w = h[6] * x + h[7] * y + h[8];
    if (!(std::fabs(w) > 1e-12))
        return Affine{1, 0, 0, 0, 1, 0};
    const double u = (h[0] * x + h[1] * y + h[2]) / w, v = (h[3] * x + h[4] * y + h[5]) / w;
    const double a11 = (h[0] - u * h[6]) / w, a12 = (h[1] - u * h[7]) / w;
    const double a21 = (h[3] - v * h[6]) / w, a22 = (h[4] - v * h[7]) / w;
    return Affine{a11, a12, u - a11 * x - a12 * y, a21, a22, v - a21 * x - a22 * y};
}

void homography_displacement(const SimParams &p, const Mat3 &h, double &mean, double &max)
{
    std::vector<std::array<double, 2>> pts;
    std::vector<char> ground;
    grid_points(p, pts, ground);
    double sum = 0;
    int n = 0;
    max = 0;
    for (size_t i = 0; i < pts.size(); i++) {
        double xo, yo;
        if (!ground[i] || !apply_h(h, pts[i][0], pts[i][1], xo, yo))
            continue;
        const double d = std::hypot(xo - pts[i][0], yo - pts[i][1]);
        sum += d;
        max = std::max(max, d);
        n++;
    }
    mean = n ? sum / n : 0.0;
}

// ---- the scene ----------------------------------------------------------------------

struct Scene::Impl {
    SimParams p;
    uint64_t seed;
    Rng layout, motion, looks, detect, camr;
    double W, H, cx, cam_h, z_far, z_near, z_clamp_lo, z_clamp_hi;
    bool moving = false;         // a moving camera (camera_moves())
    CameraPose cam;              // the camera of frame max(frame, 1)
    double cam_shake = 0.0;      // current yaw shake, radians
    int linger = 0, patience_moving = 0; // frames (a moving camera)
    double side_lo, side_hi;     // foot rows for side entries and goals
    double init_lo, init_hi;     // foot rows for the initial population
    bool side_ok[kSides] = {false, false, false, false};
    double side_w[kSides] = {0, 0, 0, 0};
    std::vector<Occluder> occ;
    std::vector<Group> groups;
    int next_person = 1, next_group = 1;
    int frame = 0;
    double dep_ema = 0.0;        // departures per frame, smoothed
    double mean_group = 1.0;

    // render cache
    mutable cv::Mat bg;
    struct Palette {                 // a moving camera's ground and backdrop
        bool ready = false;
        cv::Vec3b ground, wall;
        double ph1 = 0, ph2 = 0, ph3 = 0;
        uint64_t tiles = 0, spots = 0, panels = 0, noise = 0;
    };
    mutable Palette pal;
    mutable std::vector<cv::Mat> occ_patch;
    mutable std::vector<cv::Rect> occ_rect;

    Impl(const SimParams &params, uint64_t s)
        : p(params), seed(s), layout(s, kStreamLayout), motion(s, kStreamMotion), looks(s, kStreamLook),
          detect(s, kStreamDetect), camr(s, kStreamCamera)
    {
        moving = camera_moves(p);
        if (moving) {
            linger = (int)std::lround(kLingerSeconds * p.fps);
            patience_moving = (int)std::lround(kPatienceMoving * p.fps);
            cam_shake = p.shake * kPi / 180.0 * camr.normal();
            cam.yaw = smooth_yaw(0.0) + cam_shake;
        }
        W = p.width;
        H = p.height;
        cx = W / 2.0;
        cam_h = kRefHeight / p.height_slope;
        z_far = z_of_row(p.far_row);
        z_near = z_of_row(p.near_row);
        z_clamp_lo = z_near * 0.95;
        z_clamp_hi = z_far * 1.05;
        const double k = p.height_slope * kMaxHeight / kRefHeight; // tallest person
        // rows whose boxes reach into the image from the side
        side_lo = std::max(p.far_row, 0.06 * H);
        double vis_bound = 1e9;
        if (k < 1.0)
            vis_bound = (0.9 * H - k * p.horizon) / (1.0 - k);
        side_hi = std::min(p.near_row, vis_bound);
        if (side_hi > side_lo + 1.0) {
            side_ok[kLeft] = side_ok[kRight] = true;
            side_w[kLeft] = side_w[kRight] = side_hi - side_lo;
        }
        // the top: boxes at the far edge are above the image
        if (p.far_row <= 0.0) {
            side_ok[kTop] = true;
            side_w[kTop] = W;
        }
        // the bottom: boxes at the near edge are below the image
        if (p.near_row - k * (p.near_row - p.horizon) >= H) {
            side_ok[kBottom] = true;
            side_w[kBottom] = W;
        }
        if (!side_ok[kLeft] && !side_ok[kTop] && !side_ok[kBottom]) {
            // degenerate geometry: use the sides over the whole band anyway
            side_lo = p.far_row;
            side_hi = p.near_row;
            side_ok[kLeft] = side_ok[kRight] = true;
            side_w[kLeft] = side_w[kRight] = 1.0;
        }
        const double kr = p.height_slope;
        init_lo = p.far_row;
        if (kr < 1.0)
            init_lo = std::max(init_lo, -kr * p.horizon / (1.0 - kr)); // head inside the image
        init_lo = std::max(init_lo, 0.0);
        init_hi = std::min(p.near_row, H);
        if (!(init_hi > init_lo + 1.0)) {
            init_lo = std::max(p.far_row, 0.0);
            init_hi = std::max(init_lo + 1.0, std::min(p.near_row, H));
        }
        mean_group = 1.0 + p.group_fraction * (0.6 * 1 + 0.28 * 2 + 0.12 * 3);

        make_occluders();

        // expected dwell time: crossing the image width at the middle row
        const double mid = 0.5 * (init_lo + init_hi);
        const double ppm = p.focal / z_of_row(mid);
        const double dwell = std::max(1.0, std::max(2.0, W / ppm / p.speed_mean * 0.8) * p.fps);
        dep_ema = p.targets / dwell;

        int people = 0;
        while (people < p.targets)
            people += spawn(true);
    }

    double z_of_row(double v) const { return p.focal * cam_h / (v - p.horizon); }
    double row_of_z(double z) const { return p.horizon + p.focal * cam_h / z; }
    double x_of(double u, double z) const { return (u - cx) * z / p.focal; }

    // ---- the moving camera ----

    // yaw without the shake at time t, radians; the robot drives this way
    double smooth_yaw(double t) const
    {
        const double rate = p.pan_rate * kPi / 180.0, amp = p.pan_amplitude * kPi / 180.0;
        return rate * t + amp * std::sin(2.0 * kPi * t / p.pan_period);
    }
    // the pose of frame `frame + 1` from that of `frame` (frame >= 1)
    void advance_camera()
    {
        const double dt = 1.0 / p.fps, t0 = (frame - 1) * dt;
        if (p.cam_speed != 0.0) {
            // Simpson's rule over the frame: exact to ~1e-12 m for these turn rates
            constexpr int n = 8;
            double sx = 0.0, sz = 0.0;
            for (int k = 0; k <= n; k++) {
                const double wgt = (k == 0 || k == n) ? 1.0 : ((k & 1) ? 4.0 : 2.0);
                const double a = smooth_yaw(t0 + dt * k / n);
                sx += wgt * std::sin(a);
                sz += wgt * std::cos(a);
            }
            cam.x += p.cam_speed * dt * sx / (3.0 * n);
            cam.z += p.cam_speed * dt * sz / (3.0 * n);
        }
        const double a = std::exp(-dt / 0.3);
        cam_shake = a * cam_shake + p.shake * kPi / 180.0 * std::sqrt(1.0 - a * a) * camr.normal();
        cam.yaw = smooth_yaw(t0 + dt) + cam_shake;
    }
    // camera coordinates (across, depth) of a world ground point, and back
    void to_cam(double X, double Z, double &xc, double &zc) const
    {
        if (!moving) {
            xc = X;
            zc = Z;
            return;
        }
        const double cs = std::cos(cam.yaw), sn = std::sin(cam.yaw), dx = X - cam.x, dz = Z - cam.z;
        xc = cs * dx - sn * dz;
        zc = sn * dx + cs * dz;
    }
    void to_world(double xc, double zc, double &X, double &Z) const
    {
        if (!moving) {
            X = xc;
            Z = zc;
            return;
        }
        const double cs = std::cos(cam.yaw), sn = std::sin(cam.yaw);
        X = cam.x + cs * xc + sn * zc;
        Z = cam.z - sn * xc + cs * zc;
    }
    double ref_h(double v) const { return p.height_slope * (v - p.horizon); }
    // a foot row in [lo, hi], log-uniform in the distance below the horizon:
    // between uniform on the ground (mostly far) and uniform in the image
    double sample_row(double lo, double hi)
    {
        const double a = std::log(lo - p.horizon), b = std::log(hi - p.horizon);
        return p.horizon + std::exp(motion.uniform(a, b));
    }

    Box box_of(const Person &m) const
    {
        double X = m.X, Z = m.Z;
        if (moving) {
            to_cam(m.X, m.Z, X, Z);
            if (!(Z > kMinDepth))
                return Box{-1e9, -1e9, 1.0, 1.0}; // behind the camera: never in the image
        }
        const double v = row_of_z(Z);
        const double h = p.focal * m.height_m / Z;
        const double w = m.aspect * h;
        const double u = cx + p.focal * X / Z;
        return Box{u - w / 2.0, v - h, w, h};
    }

    bool in_image(const Box &b) const { return b.x < W && b.x + b.w > 0 && b.y < H && b.y + b.h > 0; }

    void make_occluders()
    {
        const double area_limit = 0.2 * W * H;
        double area = 0.0;
        for (int i = 0; i < p.occluder_count; i++) {
            for (int attempt = 0; attempt < 30; attempt++) {
                const double r = layout.uniform();
                const OccluderKind kind = r < 0.45 ? OccluderKind::Pillar : (r < 0.75 ? OccluderKind::Tree : OccluderKind::Wall);
                const double lo = std::max(init_lo, 0.3 * H), hi = std::min(init_hi, H) - 2.0;
                const double vo = layout.uniform(std::min(lo, hi - 1.0), hi);
                const double hp = ref_h(vo);
                double w, h;
                if (kind == OccluderKind::Wall) {
                    w = hp * layout.uniform(1.2, 2.5);
                    h = hp * layout.uniform(0.35, 0.55);
                } else {
                    w = hp * (kind == OccluderKind::Tree ? layout.uniform(0.14, 0.26) : layout.uniform(0.2, 0.4));
                    h = hp * layout.uniform(1.4, 3.0);
                }
                w = std::min(w, 0.4 * W);
                const double x = layout.uniform(0.05 * W, std::max(0.05 * W, 0.95 * W - w));
                double y = vo - h;
                if (y < 0) {
                    h += y;
                    y = 0;
                }
                Occluder o{(float)std::round(x), (float)std::round(y), (float)std::round(std::max(2.0, w)),
                           (float)std::round(std::max(2.0, h)), kind};
                bool clash = false;
                for (const Occluder &e : occ)
                    if (o.x < e.x + e.w + 10 && e.x < o.x + o.w + 10 && o.y < e.y + e.h && e.y < o.y + o.h)
                        clash = true;
                if (clash || area + (double)o.w * o.h > area_limit)
                    continue;
                area += (double)o.w * o.h;
                occ.push_back(o);
                break;
            }
        }
        for (const Occluder &o : p.occluders)
            occ.push_back(o);
    }

    // entry: a camera driving forward leaves people entering behind it
    // behind, so they never enter at the bottom
    int pick_side(int exclude, bool entry = false)
    {
        double w[kSides], total = 0.0;
        for (int s = 0; s < kSides; s++) {
            w[s] = side_ok[s] ? side_w[s] : 0.0;
            if (entry && s == kBottom && moving && p.cam_speed > 0.0)
                w[s] = 0.0;
            total += w[s];
        }
        if (exclude >= 0 && total > w[exclude] && motion.chance(0.9)) {
            total -= w[exclude];
            w[exclude] = 0.0;
        }
        double r = motion.uniform() * total;
        for (int s = 0; s < kSides; s++) {
            if (w[s] <= 0)
                continue;
            if (r < w[s])
                return s;
            r -= w[s];
        }
        for (int s = kSides - 1; s >= 0; s--)
            if (w[s] > 0)
                return s;
        return kLeft;
    }

    // a ground point just outside the image on `side`; extra: metres further out
    void border_point(int side, double extra_px_per_h, double extra_m, double &X, double &Z)
    {
        if (side == kLeft || side == kRight) {
            const double v = sample_row(side_lo, side_hi);
            Z = z_of_row(v);
            const double h = p.focal * kMaxHeight / Z;
            const double ppm = p.focal / Z;
            const double out = 0.3 * h + extra_px_per_h * h + extra_m * ppm + 4.0;
            const double u = side == kLeft ? -out : W + out;
            X = x_of(u, Z);
        } else {
            Z = side == kTop ? z_far * (1.03 + 0.005 * extra_m) : z_near * (0.97 - 0.005 * extra_m);
            Z = clampd(Z, z_clamp_lo, z_clamp_hi);
            X = x_of(motion.uniform(0.03 * W, 0.97 * W), Z);
        }
        to_world(X, Z, X, Z); // placed in the current view
    }

    // Spawns one group; inside: anywhere in the image (the initial people),
    // else at a border. Returns the number of people.
    int spawn(bool inside)
    {
        int n = 1;
        if (motion.chance(p.group_fraction)) {
            const double r = motion.uniform();
            n = r < 0.6 ? 2 : (r < 0.88 ? 3 : 4);
        }
        Group g;
        g.id = next_group++;
        int entry = -1;
        const double spread = n > 1 ? 0.35 * n + 0.3 : 0.0; // metres from the centre to the outermost member
        if (inside) {
            const double v = sample_row(init_lo, init_hi);
            g.Z = z_of_row(v);
            g.X = x_of(motion.uniform(0.03 * W, 0.97 * W), g.Z);
            to_world(g.X, g.Z, g.X, g.Z);
        } else {
            entry = pick_side(-1, true);
            border_point(entry, 0.0, spread, g.X, g.Z);
        }
        const int exit = pick_side(entry);
        border_point(exit, 0.5, 2.0 + spread, g.gX, g.gZ);
        g.base_speed = clampd(p.speed_mean + p.speed_sd * motion.normal(), 0.4 * p.speed_mean, 2.0 * p.speed_mean);
        g.pref_speed = g.base_speed;
        g.speed = g.base_speed;
        g.dev = g.dev_target = inside ? motion.uniform(-0.5, 0.5) : motion.uniform(-0.25, 0.25);
        g.heading = wrap_angle(std::atan2(g.gZ - g.Z, g.gX - g.X) + g.dev);
        if (inside && motion.chance(0.08)) {
            g.stop_left = (int)std::round(motion.uniform(0.2, 1.5) * p.stop_seconds * p.fps);
            g.speed = 0.0;
        }
        const double gap = motion.uniform(0.55, 0.75);
        for (int i = 0; i < n; i++) {
            Person m;
            m.id = next_person++;
            m.height_m = clampd(1.72 + 0.08 * motion.normal(), kMinHeight, kMaxHeight);
            m.aspect = motion.uniform(0.36, 0.44);
            m.off_l = (i - (n - 1) / 2.0) * gap;
            m.off_f = n > 1 ? 0.15 * motion.normal() : 0.0;
            m.phase = motion.uniform();
            m.speed = g.speed;
            m.look = random_look(looks);
            g.members.push_back(m);
        }
        place_members(g, false);
        if (inside)
            for (Person &m : g.members)
                m.seen = in_image(box_of(m));
        groups.push_back(std::move(g));
        return n;
    }

    void place_members(Group &g, bool move)
    {
        const double dt = 1.0 / p.fps;
        const double a = std::exp(-dt / 2.0), sd = 0.08 * std::sqrt(1.0 - a * a);
        const double ch = std::cos(g.heading), sh = std::sin(g.heading);
        for (Person &m : g.members) {
            if (move && g.members.size() > 1) {
                m.wob_f = m.wob_f * a + sd * motion.normal();
                m.wob_l = m.wob_l * a + sd * motion.normal();
            }
            const double f = m.off_f + m.wob_f, l = m.off_l + m.wob_l;
            m.X = g.X + f * ch - l * sh;
            m.Z = g.Z + f * sh + l * ch;
            if (!moving) // a moving camera may pass people: they can end up anywhere
                m.Z = std::max(m.Z, 0.5 * z_near);
            if (move) {
                m.speed = g.speed;
                m.phase += g.speed * dt / 1.4;
                m.phase -= std::floor(m.phase);
                m.age++;
            }
        }
    }

    void advance()
    {
        const double dt = 1.0 / p.fps;
        const double p_stop = per_frame(p.stop_rate, p.fps), p_turn = per_frame(p.turn_rate, p.fps);
        const double p_speed = per_frame(p.speed_change_rate, p.fps);
        const double dev_decay = std::exp(-dt / 8.0), dev_follow = 1.0 - std::exp(-dt / 1.2);
        for (Group &g : groups) {
            bool seen = false;
            for (const Person &m : g.members)
                seen = seen || m.seen;
            if (g.stop_left > 0)
                g.stop_left--;
            else if (motion.chance(p_stop) && seen)
                g.stop_left = std::max(1, (int)std::round(p.stop_seconds * motion.uniform(0.4, 1.6) * p.fps));
            if (motion.chance(p_speed))
                g.pref_speed = clampd(g.base_speed * motion.uniform(0.7, 1.3), 0.3 * p.speed_mean, 2.4 * p.speed_mean);
            if (motion.chance(p_turn))
                g.dev_target = motion.uniform(-1.2, 1.2);
            g.dev_target *= dev_decay;
            g.dev += (g.dev_target - g.dev) * dev_follow + 0.08 * std::sqrt(dt) * motion.normal();
            const double desired = std::atan2(g.gZ - g.Z, g.gX - g.X) + g.dev;
            const double diff = wrap_angle(desired - g.heading);
            const double max_turn = 1.6 * dt;
            g.heading = wrap_angle(g.heading + clampd(diff * std::min(1.0, dt / 0.4), -max_turn, max_turn));
            const double target = g.stop_left > 0 ? 0.0 : g.pref_speed;
            if (target > g.speed)
                g.speed = std::min(target, g.speed + 0.8 * dt);
            else
                g.speed = std::max(target, g.speed - 1.5 * dt);
        }
        // groups push each other apart
        const size_t n = groups.size();
        std::vector<double> px(n, 0.0), pz(n, 0.0);
        for (size_t i = 0; i < n; i++) {
            for (size_t j = i + 1; j < n; j++) {
                const double dx = groups[j].X - groups[i].X, dz = groups[j].Z - groups[i].Z;
                const double r = 0.45 + 0.3 * (double)(groups[i].members.size() + groups[j].members.size());
                if (std::fabs(dx) >= r || std::fabs(dz) >= r)
                    continue;
                const double d = std::sqrt(dx * dx + dz * dz);
                if (d >= r || d < 1e-9)
                    continue;
                const double f = 0.5 * (1.0 - d / r) / d;
                px[i] -= f * dx;
                pz[i] -= f * dz;
                px[j] += f * dx;
                pz[j] += f * dz;
            }
        }
        for (size_t i = 0; i < n; i++) {
            Group &g = groups[i];
            g.X += (g.speed * std::cos(g.heading) + px[i]) * dt;
            // a still camera keeps people within the walking band; a moving
            // one's band moves, and the image bounds the people instead
            g.Z += (g.speed * std::sin(g.heading) + pz[i]) * dt;
            if (!moving)
                g.Z = clampd(g.Z, z_clamp_lo, z_clamp_hi);
            if (std::hypot(g.gX - g.X, g.gZ - g.Z) < 0.5) {
                // at the goal but not out yet: keep going the same way
                g.gX += 3.0 * std::cos(g.heading);
                g.gZ += 3.0 * std::sin(g.heading);
                if (!moving)
                    g.gZ = clampd(g.gZ, z_clamp_lo, z_clamp_hi);
            }
            place_members(g, true);
        }
        // leave when the box has left the image (a moving camera: a while after)
        int departed = 0;
        const int patience = (int)(20.0 * p.fps);
        for (Group &g : groups) {
            auto gone = [&](Person &m) {
                if (in_image(box_of(m))) {
                    m.seen = true;
                    return false;
                }
                return m.seen || m.age > patience;
            };
            if (moving) {
                // departures count when people leave the view (and come back);
                // out of view, people are forgotten after a while or behind the camera
                auto forget = [&](Person &m) {
                    if (in_image(box_of(m))) {
                        if (m.seen && m.out > 0)
                            departed--;
                        m.seen = true;
                        m.out = 0;
                        return false;
                    }
                    double xc, zc;
                    to_cam(m.X, m.Z, xc, zc);
                    if (m.seen) {
                        if (m.out++ == 0)
                            departed++;
                        return m.out > linger || zc < 0.0;
                    }
                    if (m.age > patience_moving || zc < 0.0) {
                        departed++;
                        return true;
                    }
                    return false;
                };
                g.members.erase(std::remove_if(g.members.begin(), g.members.end(), forget), g.members.end());
                continue;
            }
            const size_t before = g.members.size();
            g.members.erase(std::remove_if(g.members.begin(), g.members.end(), gone), g.members.end());
            departed += (int)(before - g.members.size());
        }
        groups.erase(std::remove_if(groups.begin(), groups.end(), [](const Group &g) { return g.members.empty(); }),
                     groups.end());
        dep_ema += (departed - dep_ema) / (5.0 * p.fps);
    }

    void arrivals()
    {
        const int alive = count_active();
        // feed-forward: replace the smoothed departures; feedback: close the gap
        // to the target within ~1.5 s (a surplus holds arrivals back)
        const double cap = 1.15 * p.targets + 2.0; // far above the target: let people leave first
        const double people = std::max(0.0, dep_ema + (p.targets - alive) / std::max(1.0, 1.5 * p.fps));
        const int n = alive >= cap ? 0 : motion.poisson(people / mean_group);
        int added = 0;
        for (int i = 0; i < n && alive + added < cap; i++)
            added += spawn(false);
    }

    int count_alive() const
    {
        int n = 0;
        for (const Group &g : groups)
            n += (int)g.members.size();
        return n;
    }

    // people in view or entering (not those out of a moving camera's view)
    int count_active() const
    {
        if (!moving)
            return count_alive();
        int n = 0;
        for (const Group &g : groups)
            for (const Person &m : g.members)
                n += (m.seen && m.out > 0) ? 0 : 1;
        return n;
    }

    struct Visible {
        Person *m;
        int group;
        Box b;
        double foot;
    };

    std::vector<Visible> visible()
    {
        std::vector<Visible> out;
        for (Group &g : groups)
            for (Person &m : g.members) {
                const Box b = box_of(m);
                if (in_image(b))
                    out.push_back(Visible{&m, g.id, b, b.y + b.h});
            }
        return out;
    }

    Frame make_frame()
    {
        Frame fr;
        fr.index = frame;
        std::vector<Visible> vis = visible();
        std::sort(vis.begin(), vis.end(), [](const Visible &a, const Visible &b) { return a.m->id < b.m->id; });
        std::vector<std::array<double, 4>> rects;
        for (size_t i = 0; i < vis.size(); i++) {
            const Box &b = vis[i].b;
            const double x0 = std::max(b.x, 0.0), y0 = std::max(b.y, 0.0);
            const double x1 = std::min(b.x + b.w, W), y1 = std::min(b.y + b.h, H);
            const double inside = std::max(0.0, x1 - x0) * std::max(0.0, y1 - y0);
            rects.clear();
            auto add = [&](double ax, double ay, double bx, double by) {
                ax = std::max(ax, x0);
                ay = std::max(ay, y0);
                bx = std::min(bx, x1);
                by = std::min(by, y1);
                if (bx > ax && by > ay)
                    rects.push_back({ax, ay, bx, by});
            };
            for (const Occluder &o : occ)
                add(o.x, o.y, (double)o.x + o.w, (double)o.y + o.h);
            for (size_t j = 0; j < vis.size(); j++) {
                if (j == i)
                    continue;
                const bool front = vis[j].foot > vis[i].foot ||
                                   (vis[j].foot == vis[i].foot && vis[j].m->id > vis[i].m->id);
                if (front)
                    add(vis[j].b.x, vis[j].b.y, vis[j].b.x + vis[j].b.w, vis[j].b.y + vis[j].b.h);
            }
            double v = clampd((inside - union_area(rects)) / (b.w * b.h), 0.0, 1.0);
            if (v < 1e-6)
                v = 0.0; // rounding residue of a fully covered box
            else if (v > 1.0 - 1e-6)
                v = 1.0;
            fr.truth.push_back(Truth{vis[i].m->id, vis[i].group, (float)b.x, (float)b.y, (float)b.w, (float)b.h,
                                     (float)v});
        }

        // the detector
        const double mh = p.min_detect_height;
        for (size_t i = 0; i < vis.size(); i++) {
            const Truth &t = fr.truth[i];
            Person &m = *vis[i].m;
            double pd = p.recall * std::pow(std::min(1.0, t.visibility / 0.6), 1.5);
            if (mh > 0 && t.h < mh)
                pd *= t.h / mh;
            if (m.miss_run > 0) {
                m.miss_run--;
                pd = 0.0;
            } else if (detect.chance(p.miss_run_rate)) {
                m.miss_run = 1 + detect.below(7);
                pd = 0.0;
            }
            if (!(t.visibility > 0.0) || !detect.chance(pd))
                continue;
            const double s = detect.chance(0.03) ? 3.0 : 1.0;
            const double nz = p.box_noise * s;
            const double ccx = t.x + t.w / 2.0 + nz * t.w * detect.normal();
            const double ccy = t.y + t.h / 2.0 + 0.5 * nz * t.h * detect.normal();
            const double w = t.w * std::exp(nz * detect.normal());
            const double h = t.h * std::exp(nz * detect.normal());
            double c = 0.6 + 0.35 * std::sqrt(detect.uniform());
            double f = 0.45 + 0.55 * std::min(1.0, t.visibility / 0.7);
            if (mh > 0 && t.h < 2.0 * mh)
                f *= 0.75 + 0.25 * t.h / (2.0 * mh);
            c = clampd(c * f, 0.02, 0.99);
            fr.dets.push_back(gentrack_detection{(float)(ccx - w / 2.0), (float)(ccy - h / 2.0), (float)w, (float)h,
                                                 (float)c, 1});
            fr.det_truth.push_back(t.id);
        }
        const int nfp = detect.poisson(p.fp_per_frame);
        for (int i = 0; i < nfp; i++) {
            double x, y, w, h;
            if (!fr.truth.empty() && detect.chance(0.3)) {
                // a part-box or a neighbour box around a real person
                const Truth &t = fr.truth[(size_t)detect.below((int)fr.truth.size())];
                const int kind = detect.below(3);
                if (kind == 0) { // upper body
                    w = t.w * detect.uniform(0.85, 1.1);
                    h = t.h * detect.uniform(0.35, 0.5);
                    x = t.x + (t.w - w) / 2.0;
                    y = t.y;
                } else if (kind == 1) { // shifted sideways
                    w = t.w;
                    h = t.h;
                    x = t.x + (detect.chance(0.5) ? 1.0 : -1.0) * detect.uniform(0.6, 0.9) * t.w;
                    y = t.y + 0.05 * t.h * detect.normal();
                } else { // one box around two people
                    w = t.w * detect.uniform(1.9, 2.4);
                    h = t.h * detect.uniform(1.05, 1.2);
                    x = t.x + t.w / 2.0 - w / 2.0;
                    y = t.y + t.h - h;
                }
            } else {
                const double v = detect.uniform(init_lo, init_hi);
                h = std::max(8.0, ref_h(v) * detect.uniform(0.7, 1.3));
                w = h * detect.uniform(0.3, 0.6);
                x = detect.uniform(-0.3 * w, W - 0.7 * w);
                y = v - h;
            }
            const double c = detect.chance(p.fp_high_fraction) ? detect.uniform(0.4, 0.75)
                                                                 : 0.01 + 0.39 * std::pow(detect.uniform(), 2.0);
            fr.dets.push_back(gentrack_detection{(float)x, (float)y, (float)w, (float)h, (float)c, 1});
            fr.det_truth.push_back(-1);
        }
        for (size_t i = fr.dets.size(); i > 1; i--) {
            const size_t j = (size_t)detect.below((int)i);
            std::swap(fr.dets[i - 1], fr.dets[j]);
            std::swap(fr.det_truth[i - 1], fr.det_truth[j]);
        }
        return fr;
    }

    // ---- rendering ----------------------------------------------------------

    void build_cache() const
    {
        Rng tex(seed, kStreamTexture);
        bg.create((int)H, (int)W, CV_8UC3);
        const double tile = 0.6;
        const cv::Vec3b ground = hsv_to_bgr(tex.uniform(20, 50), tex.uniform(0.05, 0.25), tex.uniform(0.5, 0.7));
        const cv::Vec3b wall = hsv_to_bgr(tex.uniform(0, 360), tex.uniform(0.05, 0.3), tex.uniform(0.55, 0.8));
        const double ph1 = tex.uniform(0, 2 * kPi), ph2 = tex.uniform(0, 2 * kPi), ph3 = tex.uniform(0, 2 * kPi);
        const uint64_t tseed = tex.next();
        const int panel = std::max(8, (int)std::round(W / 17.0));
        uint64_t ns = tex.next();
        for (int v = 0; v < bg.rows; v++) {
            cv::Vec3b *row = bg.ptr<cv::Vec3b>(v);
            const double vc = v + 0.5;
            if (vc > p.horizon + 0.5) {
                const double Z = z_of_row(vc);
                const double mpp = Z / p.focal;                      // metres per pixel across
                const double mppz = Z * Z / (p.focal * cam_h);       // metres per pixel in depth
                const double fade = clampd(1.5 - 4.0 * std::max(mpp, mppz) / tile, 0.0, 1.0);
                const double jx = 0.03 + 0.6 * mpp / tile, jz = 0.03 + 0.6 * mppz / tile;
                const double tz = Z / tile;
                const double iz = std::floor(tz), fz = tz - iz;
                for (int u = 0; u < bg.cols; u++) {
                    const double X = (u + 0.5 - cx) * mpp;
                    const double tx = X / tile;
                    const double ix = std::floor(tx), fx = tx - ix;
                    const uint64_t hsh = splitmix_mix(tseed ^ ((uint64_t)(int64_t)ix * 0x9E3779B97F4A7C15ull) ^
                                                      ((uint64_t)(int64_t)iz * 0xC2B2AE3D27D4EB4Full));
                    double tone = ((double)(hsh & 0xff) / 255.0 - 0.5) * 28.0;
                    if (fx < jx || fz < jz)
                        tone -= 45.0;
                    tone *= fade;
                    tone += 14.0 * std::sin(0.35 * X + ph1) * std::sin(0.27 * Z + ph2) + 8.0 * std::sin(0.9 * X - 0.6 * Z + ph3);
                    ns += 0x9E3779B97F4A7C15ull;
                    tone += ((double)(splitmix_mix(ns) & 0xff) / 255.0 - 0.5) * 14.0;
                    for (int c = 0; c < 3; c++)
                        row[u][c] = (uchar)clampd(ground[c] + tone, 0, 255);
                }
            } else {
                for (int u = 0; u < bg.cols; u++) {
                    double tone = (u % panel < 2) ? -40.0 : 0.0;
                    if (v % (panel * 2) < 2)
                        tone -= 25.0;
                    tone += 10.0 * std::sin(u * 0.013 + ph1);
                    ns += 0x9E3779B97F4A7C15ull;
                    tone += ((double)(splitmix_mix(ns) & 0xff) / 255.0 - 0.5) * 12.0;
                    for (int c = 0; c < 3; c++)
                        row[u][c] = (uchar)clampd(wall[c] + tone, 0, 255);
                }
            }
        }
        occ_patch.clear();
        occ_rect.clear();
        const cv::Rect image(0, 0, (int)W, (int)H);
        for (const Occluder &o : occ) {
            const int x0 = (int)std::floor(o.x), y0 = (int)std::floor(o.y);
            const int x1 = (int)std::ceil((double)o.x + o.w), y1 = (int)std::ceil((double)o.y + o.h);
            const cv::Rect full(x0, y0, std::max(1, x1 - x0), std::max(1, y1 - y0));
            const cv::Rect r = full & image;
            if (r.empty())
                continue;
            cv::Mat patch(r.height, r.width, CV_8UC3);
            const double grey = tex.uniform(110, 190);
            const cv::Vec3b bark = hsv_to_bgr(tex.uniform(20, 35), tex.uniform(0.4, 0.7), tex.uniform(0.2, 0.4));
            const cv::Vec3b brick = hsv_to_bgr(tex.uniform(5, 20), tex.uniform(0.5, 0.8), tex.uniform(0.45, 0.7));
            std::vector<double> streak((size_t)full.width);
            for (double &s : streak)
                s = tex.uniform(-30, 30);
            const double joint = std::max(6.0, full.width * 1.3);
            const double bh = std::max(3.0, full.height / 6.0), bw = 2.2 * bh;
            for (int yy = 0; yy < r.height; yy++) {
                cv::Vec3b *row = patch.ptr<cv::Vec3b>(yy);
                const int gy = r.y + yy - full.y; // inside the full rectangle
                for (int xx = 0; xx < r.width; xx++) {
                    const int gx = r.x + xx - full.x;
                    const double across = (gx + 0.5) / full.width - 0.5; // -0.5 .. 0.5
                    ns += 0x9E3779B97F4A7C15ull;
                    const double noise = ((double)(splitmix_mix(ns) & 0xff) / 255.0 - 0.5) * 16.0;
                    cv::Vec3b c;
                    if (o.kind == OccluderKind::Pillar) {
                        const double shade = 0.55 + 0.45 * std::cos(across * kPi * 0.95);
                        double g = grey * shade + noise;
                        if (std::fmod(gy, joint) < 2.0)
                            g -= 35;
                        c = cv::Vec3b((uchar)clampd(g, 0, 255), (uchar)clampd(g, 0, 255), (uchar)clampd(g * 1.03, 0, 255));
                    } else if (o.kind == OccluderKind::Tree) {
                        const double shade = 0.6 + 0.4 * std::cos(across * kPi * 0.9);
                        const double t = streak[(size_t)gx] + noise;
                        c = cv::Vec3b((uchar)clampd(bark[0] * shade + t, 0, 255), (uchar)clampd(bark[1] * shade + t, 0, 255),
                                      (uchar)clampd(bark[2] * shade + t, 0, 255));
                    } else {
                        const int brow = (int)std::floor(gy / bh);
                        const double off = (brow & 1) ? bw / 2.0 : 0.0;
                        const double fxb = std::fmod(gx + off, bw), fyb = std::fmod(gy, bh);
                        if (fxb < 1.5 || fyb < 1.5) {
                            const double g = 190 + noise;
                            c = cv::Vec3b((uchar)clampd(g, 0, 255), (uchar)clampd(g, 0, 255), (uchar)clampd(g, 0, 255));
                        } else {
                            const int bi = (int)std::floor((gx + off) / bw);
                            const double var = ((double)(splitmix_mix(tseed + (uint64_t)(brow * 7919 + bi)) & 0xff) / 255.0 - 0.5) * 40.0;
                            c = cv::Vec3b((uchar)clampd(brick[0] + var + noise, 0, 255), (uchar)clampd(brick[1] + var + noise, 0, 255),
                                          (uchar)clampd(brick[2] + var + noise, 0, 255));
                        }
                    }
                    row[xx] = c;
                }
            }
            occ_patch.push_back(patch);
            occ_rect.push_back(r);
        }
    }

    // ---- rendering with a moving camera: the ground per frame, from world
    // coordinates, so that its texture moves with it ----

    void build_palette() const
    {
        Rng tex(seed, kStreamTexture);
        pal.ground = hsv_to_bgr(tex.uniform(20, 50), tex.uniform(0.05, 0.25), tex.uniform(0.5, 0.7));
        pal.wall = hsv_to_bgr(tex.uniform(0, 360), tex.uniform(0.05, 0.3), tex.uniform(0.55, 0.8));
        pal.ph1 = tex.uniform(0, 2 * kPi);
        pal.ph2 = tex.uniform(0, 2 * kPi);
        pal.ph3 = tex.uniform(0, 2 * kPi);
        pal.tiles = tex.next();
        pal.spots = tex.next();
        pal.panels = tex.next();
        pal.noise = tex.next();
        pal.ready = true;
    }

    // the share of a pixel of footprint m (metres, or radians) covered by a
    // line of half-width hw at distance d from the pixel's centre (a box filter)
    static double line_cover(double d, double hw, double m)
    {
        const double lo = std::max(d - m / 2.0, -hw), hi = std::min(d + m / 2.0, hw);
        return hi > lo ? std::min(1.0, (hi - lo) / m) : 0.0;
    }

    // One row of the ground: world points X = X0 + dX k, Z = Z0 + dZ k for
    // the pixels k = 0 .. n-1 with a footprint of m metres, their tones into
    // tone[]: 0.6 m paving tiles of random tone with dark joints, scattered
    // dark and light marks (every other 1.1 m cell), low-frequency shading.
    void ground_row(double X0, double Z0, double dX, double dZ, double m, int n, double *tone) const
    {
        constexpr double tile = 0.6, joint = 0.02, cell = 1.1;
        const double fade = clampd(1.5 - 4.0 * m / tile, 0.0, 1.0);
        // shading: sines of arguments linear in k, by the angle-addition recurrence
        struct Osc {
            double s, c, sd, cd;
            Osc(double a0, double da) : s(std::sin(a0)), c(std::cos(a0)), sd(std::sin(da)), cd(std::cos(da)) {}
            double next()
            {
                const double v = s;
                const double s2 = s * cd + c * sd;
                c = c * cd - s * sd;
                s = s2;
                return v;
            }
        };
        Osc o1(0.35 * X0 + pal.ph1, 0.35 * dX), o2(0.27 * Z0 + pal.ph2, 0.27 * dZ),
            o3(0.9 * X0 - 0.6 * Z0 + pal.ph3, 0.9 * dX - 0.6 * dZ);
        double last_ix = NAN, last_iz = NAN, last_jx = NAN, last_jz = NAN, tile_tone = 0;
        uint64_t sh = 0;
        double r = 0, sx = 0, sz = 0, amp = 0;
        bool spot = false;
        for (int k = 0; k < n; k++) {
            const double X = X0 + dX * k, Z = Z0 + dZ * k;
            const double tx = X / tile, tz = Z / tile;
            const double ix = std::floor(tx), iz = std::floor(tz), fx = tx - ix, fz = tz - iz;
            if (ix != last_ix || iz != last_iz) {
                const uint64_t th = splitmix_mix(pal.tiles ^ ((uint64_t)(int64_t)ix * 0x9E3779B97F4A7C15ull) ^
                                                 ((uint64_t)(int64_t)iz * 0xC2B2AE3D27D4EB4Full));
                tile_tone = ((double)(th & 0xff) / 255.0 - 0.5) * 28.0 * fade;
                last_ix = ix;
                last_iz = iz;
            }
            double t = tile_tone;
            const double cxl = line_cover(std::min(fx, 1.0 - fx) * tile, joint, m);
            const double czl = line_cover(std::min(fz, 1.0 - fz) * tile, joint, m);
            t -= 45.0 * (1.0 - (1.0 - cxl) * (1.0 - czl));
            const double jx = std::floor(X / cell), jz = std::floor(Z / cell);
            if (jx != last_jx || jz != last_jz) {
                sh = splitmix_mix(pal.spots ^ ((uint64_t)(int64_t)jx * 0xD6E8FEB86659FD93ull) ^
                                  ((uint64_t)(int64_t)jz * 0xA0761D6478BD642Full));
                spot = (sh & 0xff) < 128;
                r = 0.05 + 0.13 * (double)((sh >> 8) & 0xff) / 255.0;
                sx = jx * cell + r + (cell - 2 * r) * (double)((sh >> 16) & 0xffff) / 65535.0;
                sz = jz * cell + r + (cell - 2 * r) * (double)((sh >> 32) & 0xffff) / 65535.0;
                amp = (40.0 + 40.0 * (double)((sh >> 48) & 0xff) / 255.0) * (((sh >> 56) & 1) ? 1.0 : -1.0);
                if (m > 2.0 * r)
                    amp *= (2.0 * r / m) * (2.0 * r / m);
                last_jx = jx;
                last_jz = jz;
            }
            if (spot) {
                const double ex = X - sx, ez = Z - sz, reach = r + 0.5 * m;
                const double d2 = ex * ex + ez * ez;
                if (d2 < reach * reach)
                    t += amp * clampd((r - std::sqrt(d2)) / m + 0.5, 0.0, 1.0);
            }
            t += 14.0 * o1.next() * o2.next() + 8.0 * o3.next();
            tone[k] = t;
        }
    }

    // above the horizon: a backdrop at infinity (2 degree panels, 1.5 degree
    // bands), which moves with the camera's rotation only
    double backdrop_tone(double u, double v) const
    {
        const double alpha = std::atan2(u - cx, p.focal);
        const double az = cam.yaw + alpha;
        const double el = std::atan((p.horizon - v) * std::cos(alpha) / p.focal);
        const double m = std::cos(alpha) / p.focal; // radians per pixel, about
        const double pw = 2.0 * kPi / 180.0, bh = 1.5 * kPi / 180.0;
        const double ia = std::floor(az / pw), fa = az / pw - ia, fe = el / bh - std::floor(el / bh);
        const uint64_t hsh = splitmix_mix(pal.panels ^ ((uint64_t)(int64_t)ia * 0x9E3779B97F4A7C15ull));
        double tone = ((double)(hsh & 0xff) / 255.0 - 0.5) * 30.0;
        tone -= 40.0 * line_cover(std::min(fa, 1.0 - fa) * pw, 0.08 * kPi / 180.0, m);
        tone -= 25.0 * line_cover(std::min(fe, 1.0 - fe) * bh, 0.06 * kPi / 180.0, m);
        return tone;
    }

    void render_moving_ground(cv::Mat &img) const
    {
        if (!pal.ready)
            build_palette();
        img.create((int)H, (int)W, CV_8UC3);
        const double cs = std::cos(cam.yaw), sn = std::sin(cam.yaw);
        const uint64_t fseed = splitmix_mix(pal.noise ^ ((uint64_t)frame * 0x9E3779B97F4A7C15ull));
        std::vector<double> tone((size_t)img.cols);
        for (int v = 0; v < img.rows; v++) {
            cv::Vec3b *row = img.ptr<cv::Vec3b>(v);
            const double vc = v + 0.5;
            if (vc > p.horizon + 0.5) {
                // pixel u + 0.5 sees camera point (xc, zc): xc = (u + 0.5 - cx) mpp
                const double zc = z_of_row(vc), mpp = zc / p.focal;
                const double m = std::max(mpp, zc * zc / (p.focal * cam_h));
                const double xc0 = (0.5 - cx) * mpp;
                ground_row(cam.x + cs * xc0 + sn * zc, cam.z - sn * xc0 + cs * zc, cs * mpp, -sn * mpp, m,
                           img.cols, tone.data());
            } else {
                for (int u = 0; u < img.cols; u++)
                    tone[(size_t)u] = backdrop_tone(u + 0.5, vc);
            }
            const cv::Vec3b base = vc > p.horizon + 0.5 ? pal.ground : pal.wall;
            for (int u = 0; u < img.cols; u++) {
                // sensor noise: new every frame, so it has no corners that stay
                const uint64_t nh = splitmix_mix(fseed + (uint64_t)v * (uint64_t)img.cols + (uint64_t)u);
                const double t = tone[(size_t)u] + ((double)(nh & 0xff) / 255.0 - 0.5) * 10.0;
                for (int c = 0; c < 3; c++)
                    row[u][c] = (uchar)clampd(std::floor(base[c] + t + 0.5), 0, 255);
            }
        }
    }

    static cv::Point pt(double x, double y) { return cv::Point((int)std::lround(x * 8.0), (int)std::lround(y * 8.0)); }

    static void draw_person(cv::Mat &img, const Person &m, const Box &b)
    {
        const Look &L = m.look;
        const double x = b.x, y = b.y, w = b.w, h = b.h, cxp = x + w / 2.0;
        const double amp = std::min(1.0, m.speed / 1.0);
        const double swing = std::sin(2.0 * kPi * m.phase) * amp;
        const int sh = 3; // subpixel bits of pt()
        const int leg_t = std::max(1, (int)std::lround(0.16 * w));
        const int arm_t = std::max(1, (int)std::lround(0.11 * w));
        const double hip_y = y + 0.53 * h, foot_y = y + 0.97 * h;
        // far leg, then near leg
        const cv::Scalar pants = scalar(L.pants), pants_dark = scalar(scale_colour(L.pants, 0.75));
        const double fl = cxp + 0.12 * w + swing * 0.28 * w, fr = cxp - 0.12 * w - swing * 0.28 * w;
        cv::line(img, pt(cxp + 0.11 * w, hip_y), pt(fl, foot_y), pants_dark, leg_t, cv::LINE_AA, sh);
        cv::line(img, pt(cxp - 0.11 * w, hip_y), pt(fr, foot_y), pants, leg_t, cv::LINE_AA, sh);
        const cv::Size foot_ax(std::max(1, (int)std::lround(0.11 * w * 8)), std::max(1, (int)std::lround(0.03 * h * 8)));
        cv::ellipse(img, pt(fl + 0.03 * w, foot_y), foot_ax, 0, 0, 360, scalar(L.shoes), cv::FILLED, cv::LINE_AA, sh);
        cv::ellipse(img, pt(fr + 0.03 * w, foot_y), foot_ax, 0, 0, 360, scalar(L.shoes), cv::FILLED, cv::LINE_AA, sh);
        // back arm
        const double sho_y = y + 0.2 * h, hand_y = y + 0.5 * h;
        const cv::Scalar sleeve = scalar(scale_colour(L.shirt1, 0.8));
        cv::line(img, pt(cxp + 0.36 * w, sho_y), pt(cxp + 0.42 * w - swing * 0.25 * w, hand_y), sleeve, arm_t, cv::LINE_AA, sh);
        // torso: a trapezoid filled with the person's pattern
        const double top = y + 0.17 * h, bot = y + 0.56 * h;
        const double ca = std::cos(L.angle), sa = std::sin(L.angle);
        const double period = std::max(2.0, L.period * w);
        const int r0 = std::max(0, (int)std::ceil(top)), r1 = std::min(img.rows - 1, (int)std::floor(bot));
        for (int r = r0; r <= r1; r++) {
            const double t = (r - top) / (bot - top);
            const double half = (0.45 - 0.14 * t) * w;
            const int c0 = std::max(0, (int)std::ceil(cxp - half)), c1 = std::min(img.cols - 1, (int)std::floor(cxp + half));
            cv::Vec3b *row = img.ptr<cv::Vec3b>(r);
            for (int c = c0; c <= c1; c++) {
                const double dx = c - cxp, dy = r - top;
                const double s = (dx * ca + dy * sa) / period;
                bool first = s - std::floor(s) < L.duty;
                if (L.pattern == 1) {
                    const double s2 = (-dx * sa + dy * ca) / period;
                    first = first != (s2 - std::floor(s2) < 0.5);
                } else if (L.pattern == 2) {
                    first = dx * ca + dy * sa < (L.duty - 0.5) * w;
                }
                const double shade = 1.0 - 0.35 * (dx / half) * (dx / half);
                row[c] = scale_colour(first ? L.shirt1 : L.shirt2, shade);
            }
        }
        // neck, front arm, hands, head
        const cv::Scalar skin = scalar(L.skin);
        cv::line(img, pt(cxp, y + 0.13 * h), pt(cxp, top + 0.02 * h), skin, std::max(1, (int)std::lround(0.12 * w)), cv::LINE_AA, sh);
        const double hand_x = cxp - 0.42 * w + swing * 0.25 * w;
        cv::line(img, pt(cxp - 0.36 * w, sho_y), pt(hand_x, hand_y), scalar(L.shirt1), arm_t, cv::LINE_AA, sh);
        const int hand_r = std::max(1, (int)std::lround(0.06 * w * 8));
        cv::circle(img, pt(hand_x, hand_y), hand_r, skin, cv::FILLED, cv::LINE_AA, sh);
        const cv::Point head = pt(cxp, y + 0.085 * h);
        const cv::Size head_ax(std::max(1, (int)std::lround(0.15 * w * 8)), std::max(1, (int)std::lround(0.075 * h * 8)));
        cv::ellipse(img, head, head_ax, 0, 0, 360, skin, cv::FILLED, cv::LINE_AA, sh);
        cv::ellipse(img, pt(cxp, y + 0.075 * h), head_ax, 0, 180, 360, scalar(L.hair), cv::FILLED, cv::LINE_AA, sh);
    }

    void render(cv::Mat &img) const
    {
        if (moving) {
            render_moving_ground(img);
        } else {
            if (bg.empty())
                build_cache();
            bg.copyTo(img);
        }
        struct Item {
            const Person *m;
            Box b;
        };
        std::vector<Item> items;
        for (const Group &g : groups)
            for (const Person &m : g.members) {
                const Box b = box_of(m);
                if (in_image(b))
                    items.push_back(Item{&m, b});
            }
        // painter's order: far (higher feet) first
        std::sort(items.begin(), items.end(), [](const Item &a, const Item &b) {
            const double fa = a.b.y + a.b.h, fb = b.b.y + b.b.h;
            return fa != fb ? fa < fb : a.m->id < b.m->id;
        });
        for (const Item &it : items)
            draw_person(img, *it.m, it.b);
        for (size_t i = 0; i < occ_patch.size(); i++)
            occ_patch[i].copyTo(img(occ_rect[i]));
    }
};

Scene::Scene(const SimParams &params, uint64_t seed)
{
    validate(params);
    impl_ = std::make_unique<Impl>(params, seed);
}
Scene::~Scene() = default;
Scene::Scene(Scene &&) noexcept = default;
Scene &Scene::operator=(Scene &&) noexcept = default;

Scene::Frame Scene::step()
{
    Impl &s = *impl_;
    if (s.frame > 0) {
        if (s.moving)
            s.advance_camera();
        s.advance();
    }
    s.arrivals();
    s.frame++;
    return s.make_frame();
}

void Scene::render(cv::Mat &img) const { impl_->render(img); }
int Scene::frame_index() const { return impl_->frame; }
CameraPose Scene::camera() const { return impl_->cam; }

bool Scene::project(double X, double Z, double &u, double &v) const
{
    const Impl &s = *impl_;
    double xc, zc;
    s.to_cam(X, Z, xc, zc);
    if (!(zc > 0.0))
        return false;
    u = s.cx + s.p.focal * xc / zc;
    v = s.row_of_z(zc);
    return true;
}

bool Scene::ground_point(double u, double v, double &X, double &Z) const
{
    const Impl &s = *impl_;
    if (!(v > s.p.horizon))
        return false;
    const double zc = s.z_of_row(v);
    s.to_world(s.x_of(u, zc), zc, X, Z);
    return true;
}
int Scene::people_alive() const { return impl_->count_alive(); }
const SimParams &Scene::params() const { return impl_->p; }
const std::vector<Occluder> &Scene::occluders() const { return impl_->occ; }

// ---- files ------------------------------------------------------------------------

namespace {

namespace fs = std::filesystem;

class OutFile {
public:
    explicit OutFile(const fs::path &path) : path_(path.string()), f_(std::fopen(path_.c_str(), "wb"))
    {
        if (!f_)
            throw std::runtime_error(path_ + ": cannot open for writing: " + std::generic_category().message(errno));
    }
    ~OutFile()
    {
        if (f_)
            std::fclose(f_);
    }
    OutFile(const OutFile &) = delete;
    OutFile &operator=(const OutFile &) = delete;
    void write(const std::string &s)
    {
        if (!s.empty() && std::fwrite(s.data(), 1, s.size(), f_) != s.size())
            throw std::runtime_error(path_ + ": write failed: " + std::generic_category().message(errno));
    }
    void close()
    {
        std::FILE *f = f_;
        f_ = nullptr;
        if (std::fclose(f) != 0)
            throw std::runtime_error(path_ + ": write failed: " + std::generic_category().message(errno));
    }

private:
    std::string path_;
    std::FILE *f_;
};

void make_dir(const fs::path &d)
{
    std::error_code ec;
    fs::create_directories(d, ec);
    if (ec || !fs::is_directory(d))
        throw std::runtime_error(d.string() + ": cannot create directory" + (ec ? ": " + ec.message() : std::string()));
}

} // namespace

SequenceSummary write_sequence(const std::string &dir, const SimParams &params, uint64_t seed, bool images,
                               std::ostream *progress)
{
    validate(params);
    const fs::path root(dir);
    make_dir(root / "gt");
    make_dir(root / "det");
    if (images)
        make_dir(root / "img1");

    std::string name;
    {
        std::error_code ec;
        fs::path abs = fs::absolute(root, ec).lexically_normal();
        if (!abs.has_filename())
            abs = abs.parent_path();
        name = abs.filename().string();
        if (name.empty())
            name = "gentrack-sim-" + params.name;
    }
    {
        std::string s = "[Sequence]\nname=" + name + "\nimDir=img1\nframeRate=";
        if (params.fps == std::floor(params.fps))
            put_int(s, (long long)params.fps);
        else {
            char buf[64];
            const auto res = std::to_chars(buf, buf + sizeof buf, params.fps); // shortest exact form
            s.append(buf, res.ptr);
        }
        s += "\nseqLength=";
        put_int(s, params.frames);
        s += "\nimWidth=";
        put_int(s, params.width);
        s += "\nimHeight=";
        put_int(s, params.height);
        s += "\nimExt=.jpg\n";
        OutFile f(root / "seqinfo.ini");
        f.write(s);
        f.close();
    }

    OutFile gt(root / "gt" / "gt.txt");
    OutFile det(root / "det" / "det.txt");
    OutFile cmc(root / "cmc.txt");
    OutFile cmc_affine(root / "cmc_affine.txt");
    Scene scene(params, seed);
    const bool moving = camera_moves(params);
    CameraPose prev = scene.camera();
    double motion_sum = 0.0;
    SequenceSummary sum;
    std::set<int> ids;
    cv::Mat img;
    const std::vector<int> jpeg = {cv::IMWRITE_JPEG_QUALITY, 90};
    const int every = std::max(1, params.frames / 100);
    std::string g, d, c, a;
    for (int f = 1; f <= params.frames; f++) {
        const Scene::Frame fr = scene.step();
        g.clear();
        d.clear();
        c.clear();
        a.clear();
        {
            // the camera motion from the previous frame (frame 1, a still camera: identity)
            Mat3 h{1, 0, 0, 0, 1, 0, 0, 0, 1};
            Affine af{1, 0, 0, 0, 1, 0};
            if (moving && f > 1) {
                h = ground_homography(params, prev, scene.camera());
                af = affine_fit(params, h);
                double mean = 0, most = 0;
                homography_displacement(params, h, mean, most);
                motion_sum += mean;
                sum.camera_px_max = std::max(sum.camera_px_max, most);
            }
            prev = scene.camera();
            put_int(c, f);
            for (double v : h) {
                c += ',';
                put_double(c, v);
            }
            c += '\n';
            put_int(a, f);
            for (double v : af) {
                a += ',';
                put_double(a, v);
            }
            a += '\n';
        }
        for (const Truth &t : fr.truth) {
            put_int(g, f);
            g += ',';
            put_int(g, t.id);
            g += ',';
            put_fixed(g, t.x, 2);
            g += ',';
            put_fixed(g, t.y, 2);
            g += ',';
            put_fixed(g, t.w, 2);
            g += ',';
            put_fixed(g, t.h, 2);
            g += ",1,1,";
            put_fixed(g, t.visibility, 4);
            g += '\n';
            ids.insert(t.id);
        }
        for (const gentrack_detection &dt : fr.dets) {
            put_int(d, f);
            d += ",-1,";
            put_fixed(d, dt.x, 2);
            d += ',';
            put_fixed(d, dt.y, 2);
            d += ',';
            put_fixed(d, dt.w, 2);
            d += ',';
            put_fixed(d, dt.h, 2);
            d += ',';
            put_fixed(d, dt.confidence, 4);
            d += ",-1,-1,-1\n";
        }
        gt.write(g);
        det.write(d);
        cmc.write(c);
        cmc_affine.write(a);
        sum.gt_rows += fr.truth.size();
        sum.detections += fr.dets.size();
        sum.max_at_once = std::max(sum.max_at_once, (int)fr.truth.size());
        if (images) {
            scene.render(img);
            char file[32];
            std::snprintf(file, sizeof file, "%06d.jpg", f);
            const fs::path out = root / "img1" / file;
            bool ok = false;
            try {
                ok = cv::imwrite(out.string(), img, jpeg);
            } catch (const cv::Exception &e) {
                throw std::runtime_error(out.string() + ": cannot write image: " + e.what());
            }
            if (!ok)
                throw std::runtime_error(out.string() + ": cannot write image");
        }
        if (progress && (f % every == 0 || f == params.frames)) {
            *progress << "\rgentrack-sim: frame " << f << "/" << params.frames << std::flush;
            if (f == params.frames)
                *progress << "\n";
        }
    }
    gt.close();
    det.close();
    cmc.close();
    cmc_affine.close();
    sum.frames = params.frames;
    if (params.frames > 1)
        sum.camera_px = motion_sum / (params.frames - 1);
    sum.people = (int)ids.size();
    return sum;
}

} // namespace gtk
