// Tests of tools/hog.{hpp,cpp}: the integral HoG equals the brute-force
// reference, orientations land in the documented bins, normalisation and
// degenerate boxes behave as documented, and descriptors tell textures apart.
#include "hog.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

extern "C" {
#include <stdarg.h>
#include <stddef.h>
#include <setjmp.h>
#include <cmocka.h>
}

namespace {

constexpr double kPi = 3.14159265358979323846;

cv::Mat noise_bgr(int w, int h, uint64_t seed)
{
    cv::Mat m(h, w, CV_8UC3);
    cv::RNG rng(seed);
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    return m;
}

// Sinusoidal stripes whose intensity varies along direction theta (degrees,
// image coordinates, y down): the gradient points along theta (or theta+180).
cv::Mat stripes(int w, int h, double theta_deg, double period)
{
    cv::Mat m(h, w, CV_8UC1);
    const double c = std::cos(theta_deg * kPi / 180), s = std::sin(theta_deg * kPi / 180);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            m.at<uint8_t>(y, x) =
                cv::saturate_cast<uint8_t>(128 + 100 * std::sin(2 * kPi * (x * c + y * s) / period));
    return m;
}

cv::Mat ramp(int w, int h)
{
    cv::Mat m(h, w, CV_32FC1);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            m.at<float>(y, x) = 0.3f * x + 0.7f * y + 0.002f * x * y;
    return m;
}

// A textured "person": a tall rectangle of checker + noise on a smooth background.
cv::Mat person_scene(int w, int h, uint64_t seed)
{
    cv::Mat m(h, w, CV_8UC3);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            m.at<cv::Vec3b>(y, x) = cv::Vec3b((uint8_t)(60 + x / 8), (uint8_t)(90 + y / 8), 120);
    cv::RNG rng(seed);
    const cv::Rect body(w / 3, h / 5, w / 6, h / 2);
    for (int y = body.y; y < body.y + body.height; ++y)
        for (int x = body.x; x < body.x + body.width; ++x) {
            const int chk = (((x - body.x) / 5 + (y - body.y) / 7) & 1) ? 200 : 40;
            const int v = chk + (int)rng.uniform(-20, 21);
            m.at<cv::Vec3b>(y, x) = cv::Vec3b(cv::saturate_cast<uint8_t>(v),
                                              cv::saturate_cast<uint8_t>(v / 2),
                                              cv::saturate_cast<uint8_t>(255 - v));
        }
    return m;
}

double l2(const std::vector<float> &v)
{
    double s = 0;
    for (float f : v)
        s += (double)f * f;
    return std::sqrt(s);
}

double cosine(const std::vector<float> &a, const std::vector<float> &b)
{
    double d = 0;
    for (size_t i = 0; i < a.size(); ++i)
        d += (double)a[i] * b[i];
    const double na = l2(a), nb = l2(b);
    return (na > 0 && nb > 0) ? d / (na * nb) : 0.0;
}

struct Box {
    float x, y, w, h;
};

// Inside, partly outside, tiny, huge and wholly outside boxes.
std::vector<Box> random_boxes(int W, int H, int n, uint64_t seed)
{
    cv::RNG rng(seed);
    std::vector<Box> v;
    for (int i = 0; i < n; ++i) {
        Box b;
        switch (i % 5) {
        case 0:  // inside
            b.w = rng.uniform(2.f, W * 0.5f);
            b.h = rng.uniform(2.f, H * 0.8f);
            b.x = rng.uniform(0.f, W - b.w);
            b.y = rng.uniform(0.f, H - b.h);
            break;
        case 1:  // straddling the border
            b.w = rng.uniform(4.f, W * 0.7f);
            b.h = rng.uniform(4.f, H * 0.9f);
            b.x = rng.uniform(-b.w, (float)W);
            b.y = rng.uniform(-b.h, (float)H);
            break;
        case 2:  // tiny
            b.w = rng.uniform(0.f, 4.f);
            b.h = rng.uniform(0.f, 4.f);
            b.x = rng.uniform(-2.f, W + 1.f);
            b.y = rng.uniform(-2.f, H + 1.f);
            break;
        case 3:  // huge
            b.w = rng.uniform(W * 0.8f, W * 3.f);
            b.h = rng.uniform(H * 0.8f, H * 3.f);
            b.x = rng.uniform(-b.w * 0.7f, W * 0.5f);
            b.y = rng.uniform(-b.h * 0.7f, H * 0.5f);
            break;
        default:  // anything, often wholly outside
            b.w = rng.uniform(0.f, W * 1.f);
            b.h = rng.uniform(0.f, H * 1.f);
            b.x = rng.uniform(-2.f * W, 2.f * W);
            b.y = rng.uniform(-2.f * H, 2.f * H);
            break;
        }
        v.push_back(b);
    }
    return v;
}

// Max |integral - reference| over boxes; also checks ranges and norms.
double compare_with_reference(const cv::Mat &img, const gtk::HogParams &p,
                              const std::vector<Box> &boxes)
{
    gtk::IntegralHog hog(p);
    hog.set_frame(img);
    const int L = hog.length();
    std::vector<float> a((size_t)L), r((size_t)L);
    double worst = 0;
    for (const Box &b : boxes) {
        hog.describe(b.x, b.y, b.w, b.h, a.data());
        gtk::reference_describe(img, b.x, b.y, b.w, b.h, p, r.data());
        for (int k = 0; k < L; ++k) {
            const double d = std::fabs((double)a[(size_t)k] - r[(size_t)k]);
            worst = std::max(worst, d);
            if (d > 1e-4)
                fail_msg("box (%g %g %g %g) element %d: integral %.7f reference %.7f", b.x, b.y, b.w,
                         b.h, k, a[(size_t)k], r[(size_t)k]);
            assert_true(a[(size_t)k] >= 0.f && a[(size_t)k] <= 1.f);
        }
        const double n = l2(a);
        assert_true(n == 0.0 || std::fabs(n - 1.0) < 1e-5);
    }
    return worst;
}

void test_length(void **)
{
    gtk::IntegralHog def;
    assert_int_equal(def.length(), 72);
    assert_int_equal(gtk::hog_length(gtk::HogParams{}), 72);
    gtk::HogParams p;
    p.cells_x = 3;
    p.cells_y = 5;
    p.bins = 12;
    p.signed_gradient = true;
    assert_int_equal(gtk::IntegralHog(p).length(), 180);
    bool threw = false;
    try {
        gtk::HogParams bad;
        bad.bins = 0;
        gtk::IntegralHog h(bad);
    } catch (const std::invalid_argument &) {
        threw = true;
    }
    assert_true(threw);
    threw = false;
    try {
        gtk::IntegralHog h;
        h.set_frame(cv::Mat(10, 10, CV_64FC1, cv::Scalar(0)));
    } catch (const std::invalid_argument &) {
        threw = true;
    }
    assert_true(threw);
}

void test_reference_noise(void **)
{
    const cv::Mat img = noise_bgr(320, 240, 12345);
    const auto boxes = random_boxes(img.cols, img.rows, 500, 777);
    const double w1 = compare_with_reference(img, gtk::HogParams{}, boxes);
    gtk::HogParams s;
    s.signed_gradient = true;
    s.cells_x = 3;
    s.cells_y = 5;
    s.bins = 12;
    const double w2 = compare_with_reference(img, s, boxes);
    gtk::HogParams one;
    one.cells_x = one.cells_y = one.bins = 1;
    const double w3 = compare_with_reference(img, one, boxes);
    print_message("noise 320x240: max |integral - reference| %.2e (default), %.2e (3x5x12 signed), "
                  "%.2e (1x1x1)\n", w1, w2, w3);
}

void test_reference_patterns(void **)
{
    const auto boxes = random_boxes(200, 160, 300, 4242);
    double worst = 0;
    worst = std::max(worst, compare_with_reference(ramp(200, 160), gtk::HogParams{}, boxes));
    for (double th : {0.0, 30.0, 90.0, 135.0})
        worst = std::max(worst, compare_with_reference(stripes(200, 160, th, 9.0), gtk::HogParams{}, boxes));
    worst = std::max(worst, compare_with_reference(person_scene(200, 160, 5), gtk::HogParams{}, boxes));
    cv::Mat g16;
    noise_bgr(200, 160, 9).convertTo(g16, CV_16UC3, 257.0);
    worst = std::max(worst, compare_with_reference(g16, gtk::HogParams{}, boxes));
    cv::Mat bgra;
    cv::cvtColor(person_scene(200, 160, 6), bgra, cv::COLOR_BGR2BGRA);
    worst = std::max(worst, compare_with_reference(bgra, gtk::HogParams{}, boxes));
    print_message("patterns (ramp, stripes, person, 16-bit, BGRA): max diff %.2e\n", worst);
}

void test_reference_full_hd(void **)
{
    // Integral values are largest at the bottom right of a big noisy frame:
    // the double integrals must still give small cells exactly.
    const cv::Mat img = noise_bgr(1920, 1080, 99);
    std::vector<Box> boxes = random_boxes(img.cols, img.rows, 60, 31337);
    cv::RNG rng(5);
    for (int i = 0; i < 60; ++i) {
        const float w = rng.uniform(1.f, 12.f), h = rng.uniform(1.f, 24.f);
        boxes.push_back(Box{rng.uniform(1800.f, 1920.f - w), rng.uniform(980.f, 1080.f - h), w, h});
    }
    const double worst = compare_with_reference(img, gtk::HogParams{}, boxes);
    print_message("noise 1920x1080: max |integral - reference| %.2e\n", worst);
}

void test_stripe_orientations(void **)
{
    // Stripes whose intensity varies along theta put the mass in the bin(s)
    // around theta (mod 180); vertical stripes (theta 0) in bin 0.
    gtk::IntegralHog hog;
    const int L = hog.length(), B = 9;
    std::vector<float> d((size_t)L);
    for (int t = 0; t < 9; ++t) {
        const double th = t * 20.0;
        hog.set_frame(stripes(160, 200, th, 12.0));
        hog.describe(30, 20, 60, 120, d.data());
        std::vector<double> per_bin(B, 0.0);
        double tot = 0;
        for (int k = 0; k < L; ++k) {
            per_bin[(size_t)(k % B)] += d[(size_t)k];
            tot += d[(size_t)k];
        }
        const double share = per_bin[(size_t)t] / tot;
        print_message("stripes at %5.1f deg: %.3f of the mass in bin %d\n", th, share, t);
        assert_true(share > 0.8);
        // every cell agrees
        for (int c = 0; c < L / B; ++c) {
            int arg = 0;
            for (int b = 1; b < B; ++b)
                if (d[(size_t)(c * B + b)] > d[(size_t)(c * B + arg)])
                    arg = b;
            assert_int_equal(arg, t);
        }
    }
    // Horizontal stripes: vertical gradient, 90 degrees, halfway between bins 4 and 5.
    hog.set_frame(stripes(160, 200, 90.0, 12.0));
    hog.describe(30, 20, 60, 120, d.data());
    double b45 = 0, tot = 0;
    for (int k = 0; k < L; ++k) {
        tot += d[(size_t)k];
        if (k % B == 4 || k % B == 5)
            b45 += d[(size_t)k];
    }
    assert_true(b45 / tot > 0.95);
    // Exact vertical stripes (a step pattern): all mass in bin 0, exactly.
    cv::Mat v(100, 100, CV_8UC1);
    for (int x = 0; x < 100; ++x)
        v.col(x).setTo(((x / 4) & 1) ? 220 : 30);
    hog.set_frame(v);
    hog.describe(10, 10, 50, 80, d.data());
    for (int k = 0; k < L; ++k)
        if (k % B != 0)
            assert_true(d[(size_t)k] == 0.f);
    assert_true(std::fabs(l2(d) - 1.0) < 1e-6);
    // Signed: a left-to-right step up is 0 degrees, a step down 180 degrees.
    gtk::HogParams sp;
    sp.cells_x = sp.cells_y = 1;
    sp.bins = 8;
    sp.signed_gradient = true;
    gtk::IntegralHog sh(sp);
    cv::Mat step(20, 20, CV_8UC1, cv::Scalar(0));
    step.colRange(10, 20).setTo(200);
    sh.set_frame(step);
    std::vector<float> s8(8);
    sh.describe(0, 0, 20, 20, s8.data());
    assert_true(s8[0] > 0.99f);
    cv::Mat step_down = 200 - step;
    sh.set_frame(step_down);
    sh.describe(0, 0, 20, 20, s8.data());
    assert_true(s8[4] > 0.99f);
}

void test_degenerate_boxes(void **)
{
    gtk::IntegralHog hog;
    const int L = hog.length();
    std::vector<float> d((size_t)L, 7.f);
    auto all_zero = [&]() {
        for (float f : d)
            if (f != 0.f)
                return false;
        return true;
    };
    // no frame yet
    hog.describe(0, 0, 10, 10, d.data());
    assert_true(all_zero());
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const float inf = std::numeric_limits<float>::infinity();
    assert_int_equal(gtk::integral_hog_describe_fn(&hog, nullptr, 0, nullptr), -1);
    assert_int_equal(gtk::integral_hog_describe_fn(nullptr, nullptr, 0, nullptr), -1);

    const cv::Mat img = noise_bgr(100, 80, 3);
    hog.set_frame(img);
    assert_int_equal(hog.width(), 100);
    assert_int_equal(hog.height(), 80);
    const Box zero_boxes[] = {
        {-50, 10, 40, 20},   {-50, 10, 50, 20}, {100, 10, 30, 20},  {10, -30, 20, 30},
        {10, 80, 20, 30},    {500, 500, 10, 10}, {10, 10, 0, 10},   {10, 10, 10, 0},
        {10, 10, -5, 10},    {10, 10, 0.5f, 1.5f}, {99.6f, 10, 5, 5}, {nan, 10, 5, 5},
        {10, 10, inf, 5},    {-inf, 0, inf, 5},   {10.2f, 10.2f, 0.2f, 40},
    };
    for (const Box &b : zero_boxes) {
        std::fill(d.begin(), d.end(), 7.f);
        hog.describe(b.x, b.y, b.w, b.h, d.data());
        if (!all_zero())
            fail_msg("box (%g %g %g %g) should give zeros", b.x, b.y, b.w, b.h);
        gtk::reference_describe(img, b.x, b.y, b.w, b.h, gtk::HogParams{}, d.data());
        assert_true(all_zero());
    }
    // 1x1 boxes (the library clamps sizes to 1 px) and boxes past the border work.
    const Box ok_boxes[] = {{0, 0, 1, 1}, {99, 79, 1, 1}, {-10, -10, 11, 11}, {50, 40, 1e6f, 1e6f},
                            {-1e6f, -1e6f, 2e6f, 2e6f}, {10.4f, 10.4f, 1, 1}};
    for (const Box &b : ok_boxes) {
        hog.describe(b.x, b.y, b.w, b.h, d.data());
        assert_true(std::fabs(l2(d) - 1.0) < 1e-5);
    }
    // A flat image gives zeros everywhere.
    hog.set_frame(cv::Mat(50, 50, CV_8UC3, cv::Scalar(10, 20, 30)));
    hog.describe(5, 5, 20, 30, d.data());
    assert_true(all_zero());
    // A frame of an unsupported type throws and keeps the previous frame.
    bool threw = false;
    try {
        hog.set_frame(cv::Mat(10, 10, CV_64FC1, cv::Scalar(0)));
    } catch (const std::invalid_argument &) {
        threw = true;
    }
    assert_true(threw);
    assert_int_equal(hog.width(), 50);
    // Clearing the frame.
    hog.set_frame(cv::Mat());
    assert_int_equal(hog.width(), 0);
    hog.describe(0, 0, 10, 10, d.data());
    assert_true(all_zero());
}

void test_batch_and_callback(void **)
{
    const cv::Mat img = person_scene(300, 200, 8);
    gtk::IntegralHog hog;
    hog.set_frame(img);
    const int L = hog.length();
    const auto bs = random_boxes(300, 200, 50, 1);
    std::vector<gentrack_rect> rects;
    for (const Box &b : bs)
        rects.push_back(gentrack_rect{b.x, b.y, b.w, b.h});
    std::vector<float> batch(rects.size() * (size_t)L), cb(rects.size() * (size_t)L), one((size_t)L);
    hog.describe_batch(rects.data(), (uint32_t)rects.size(), batch.data());
    assert_int_equal(gtk::integral_hog_describe_fn(&hog, rects.data(), (uint32_t)rects.size(), cb.data()), 0);
    for (size_t i = 0; i < rects.size(); ++i) {
        hog.describe(rects[i].x, rects[i].y, rects[i].w, rects[i].h, one.data());
        for (int k = 0; k < L; ++k) {
            assert_true(batch[i * L + (size_t)k] == one[(size_t)k]);
            assert_true(cb[i * L + (size_t)k] == one[(size_t)k]);
        }
    }
    hog.describe_batch(rects.data(), 0, nullptr);  // n = 0 writes nothing
}

void test_thread_count_independent(void **)
{
    // Column strips have a fixed width: the integrals, hence the
    // descriptors, are bit-identical whatever the number of threads.
    const cv::Mat img = noise_bgr(700, 300, 17);  // not a multiple of the strip width
    const int saved = cv::getNumThreads();
    gtk::IntegralHog h1, h4;
    cv::setNumThreads(1);
    h1.set_frame(img);
    cv::setNumThreads(saved);  // all the threads OpenCV allows
    h4.set_frame(img);
    const auto bs = random_boxes(700, 300, 200, 8);
    std::vector<float> a((size_t)h1.length()), b((size_t)h1.length());
    for (const Box &x : bs) {
        h1.describe(x.x, x.y, x.w, x.h, a.data());
        h4.describe(x.x, x.y, x.w, x.h, b.data());
        assert_memory_equal(a.data(), b.data(), sizeof(float) * a.size());
    }
    print_message("1 vs %d threads identical; memory for 700x300: %.1f MB\n", saved,
                  h1.memory_bytes() / 1048576.0);
}

void test_similarity(void **)
{
    // The same patch pasted at two places on a noisy background, exactly boxed
    // (border pixels see different neighbours), and slightly offset.
    cv::Mat bg = noise_bgr(400, 300, 21);
    cv::GaussianBlur(bg, bg, cv::Size(0, 0), 3.0);
    const cv::Mat person = person_scene(240, 300, 77)(cv::Rect(80, 60, 40, 150)).clone();
    cv::Mat stripes_patch;
    cv::cvtColor(stripes(40, 150, 60.0, 7.0), stripes_patch, cv::COLOR_GRAY2BGR);
    cv::Mat noise_patch = noise_bgr(40, 150, 1234);
    cv::Mat img = bg.clone();
    person.copyTo(img(cv::Rect(20, 30, 40, 150)));
    person.copyTo(img(cv::Rect(250, 100, 40, 150)));
    stripes_patch.copyTo(img(cv::Rect(120, 20, 40, 150)));
    noise_patch.copyTo(img(cv::Rect(180, 120, 40, 150)));
    gtk::IntegralHog hog;
    hog.set_frame(img);
    const int L = hog.length();
    std::vector<float> a((size_t)L), b((size_t)L), a2((size_t)L), s((size_t)L), n((size_t)L),
        g((size_t)L);
    hog.describe(20, 30, 40, 150, a.data());
    hog.describe(250, 100, 40, 150, b.data());
    hog.describe(21.3f, 31.6f, 40, 150, a2.data());  // tracker boxes are not pixel-aligned
    hog.describe(120, 20, 40, 150, s.data());
    hog.describe(180, 120, 40, 150, n.data());
    hog.describe(320, 60, 40, 150, g.data());  // plain blurred background
    const double same = cosine(a, b), shifted = cosine(a, a2);
    const double vs_stripes = cosine(a, s), vs_noise = cosine(a, n), vs_bg = cosine(a, g);
    const double stripes_noise = cosine(s, n);
    print_message("cosine: same patch %.4f, shifted by (1.3, 1.6) px %.4f; person vs stripes %.4f, "
                  "vs noise %.4f, vs background %.4f; stripes vs noise %.4f\n",
                  same, shifted, vs_stripes, vs_noise, vs_bg, stripes_noise);
    assert_true(same > 0.99);
    assert_true(shifted > 0.95);
    assert_true(vs_stripes < 0.99);
    assert_true(vs_noise < 0.99);
    assert_true(vs_bg < 0.99);
    assert_true(stripes_noise < 0.99);
    assert_true(vs_stripes < same && vs_noise < same && vs_bg < same);
}

void test_cv_hog_baseline(void **)
{
    assert_int_equal(gtk::cv_hog_length(), 3780);
    const cv::Mat img = person_scene(300, 200, 8);
    std::vector<float> d((size_t)gtk::cv_hog_length(), 5.f);
    gtk::cv_hog_describe(img, 100, 40, 50, 100, d.data());
    double sum = 0;
    for (float f : d) {
        assert_true(f >= 0.f);
        sum += f;
    }
    assert_true(sum > 0);
    gtk::cv_hog_describe(img, -100, 40, 50, 100, d.data());  // wholly outside
    for (float f : d)
        assert_true(f == 0.f);
    gtk::cv_hog_describe(img, 290, 190, 30, 30, d.data());  // partly outside, 10x10 crop
    cv::Mat gray;
    cv::cvtColor(img, gray, cv::COLOR_BGR2GRAY);
    gtk::cv_hog_describe(gray, 100, 40, 50, 100, d.data());
}

void test_timing_small(void **)
{
    // Informational: times at 640x480 (tools/hog_bench.cpp does 1920x1080).
    const cv::Mat img = noise_bgr(640, 480, 2);
    gtk::IntegralHog hog;
    hog.set_frame(img);  // allocation and OpenCV's thread pool start-up
    using C = std::chrono::steady_clock;
    auto t0 = C::now();
    hog.set_frame(img);
    auto t1 = C::now();
    const auto bs = random_boxes(640, 480, 2000, 3);
    std::vector<float> d((size_t)hog.length());
    double sink = 0;
    for (const Box &b : bs) {
        hog.describe(b.x, b.y, b.w, b.h, d.data());
        sink += d[0];
    }
    auto t2 = C::now();
    print_message("640x480: set_frame %.2f ms, describe %.3f us/box (sink %.1f)\n",
                  std::chrono::duration<double, std::milli>(t1 - t0).count(),
                  std::chrono::duration<double, std::micro>(t2 - t1).count() / bs.size(), sink);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_length),
        cmocka_unit_test(test_reference_noise),
        cmocka_unit_test(test_reference_patterns),
        cmocka_unit_test(test_reference_full_hd),
        cmocka_unit_test(test_stripe_orientations),
        cmocka_unit_test(test_degenerate_boxes),
        cmocka_unit_test(test_batch_and_callback),
        cmocka_unit_test(test_thread_count_independent),
        cmocka_unit_test(test_similarity),
        cmocka_unit_test(test_cv_hog_baseline),
        cmocka_unit_test(test_timing_small),
    };
    return cmocka_run_group_tests(tests, nullptr, nullptr);
}
