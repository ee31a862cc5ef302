// Tests of tools/colour.{hpp,cpp}: the integral colour histogram equals the
// pixel-counting reference, pixels land in the documented bins, degenerate
// boxes give zeros, and differently dressed people are told apart.
#include "colour.hpp"

#include <cmath>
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

cv::Mat noise_bgr(int w, int h, uint64_t seed)
{
    cv::Mat m(h, w, CV_8UC3);
    cv::RNG rng(seed);
    rng.fill(m, cv::RNG::UNIFORM, 0, 256);
    return m;
}

double cosine(const std::vector<float> &a, const std::vector<float> &b)
{
    double ab = 0, aa = 0, bb = 0;
    for (size_t i = 0; i < a.size(); i++) {
        ab += a[i] * b[i];
        aa += a[i] * a[i];
        bb += b[i] * b[i];
    }
    return aa > 0 && bb > 0 ? ab / std::sqrt(aa * bb) : 0.0;
}

void test_length_and_bins(void **)
{
    gtk::IntegralColour c;
    assert_int_equal(c.bins(), 8 * 3 + 4);
    assert_int_equal(c.length(), 2 * 28);
    // achromatic: S < 48, by value in four steps
    assert_int_equal(c.bin_of(100, 10, 0), 24);
    assert_int_equal(c.bin_of(100, 47, 255), 27);
    assert_int_equal(c.bin_of(0, 0, 128), 26);
    // chromatic: hue sector * 3 + saturation step of 48..255
    assert_int_equal(c.bin_of(0, 48, 200), 0);
    assert_int_equal(c.bin_of(0, 255, 200), 2);
    assert_int_equal(c.bin_of(179, 120, 10), 7 * 3 + 1);
    assert_int_equal(c.bin_of(23, 200, 10), 1 * 3 + 2);
    gtk::ColourParams bad;
    bad.hue_bins = 0;
    bool threw = false;
    try {
        gtk::IntegralColour x(bad);
    } catch (const std::invalid_argument &) {
        threw = true;
    }
    assert_true(threw);
    bad = gtk::ColourParams{};
    bad.margin = 0.5f;
    threw = false;
    try {
        gtk::IntegralColour x(bad);
    } catch (const std::invalid_argument &) {
        threw = true;
    }
    assert_true(threw);
}

// The integral form against counting pixels, on noise, for boxes inside,
// across the border, tiny and huge, at both downscales.
void test_reference(void **)
{
    const cv::Mat img = noise_bgr(321, 243, 7);
    cv::RNG rng(11);
    for (int ds = 1; ds <= 2; ds++) {
        gtk::ColourParams p;
        p.downscale = ds;
        gtk::IntegralColour c(p);
        c.set_frame(img);
        std::vector<float> a(c.length()), b(c.length());
        for (int i = 0; i < 300; i++) {
            const float x = rng.uniform(-80.0f, 330.0f), y = rng.uniform(-80.0f, 250.0f);
            const float w = rng.uniform(0.5f, 200.0f), h = rng.uniform(0.5f, 260.0f);
            c.describe(x, y, w, h, a.data());
            gtk::reference_colour(img, x, y, w, h, p, b.data());
            for (int k = 0; k < c.length(); k++)
                assert_true(std::fabs(a[k] - b[k]) <= 1e-6f);
        }
    }
}

void test_degenerate(void **)
{
    gtk::IntegralColour c;
    std::vector<float> out(c.length(), 7.0f);
    auto zeros = [&]() {
        for (float v : out)
            if (v != 0.0f)
                return false;
        return true;
    };
    c.describe(10, 10, 20, 40, out.data()); // no frame yet
    assert_true(zeros());
    c.set_frame(noise_bgr(200, 100, 3));
    const float bad[][4] = {{NAN, 0, 10, 10}, {0, 0, 0, 10}, {0, 0, 10, -1}, {500, 500, 10, 10},
                            {-50, -50, 10, 10}, {0, 0, INFINITY, 10}, {10, 10, 1, 1}};
    for (const auto &b : bad) {
        c.describe(b[0], b[1], b[2], b[3], out.data());
        assert_true(zeros());
    }
    c.describe(10, 10, 60, 60, out.data());
    double n = 0;
    for (float v : out)
        n += v * v;
    assert_true(std::fabs(n - 1.0) < 1e-5); // unit length
    bool threw = false;
    try {
        c.set_frame(cv::Mat(10, 10, CV_8UC1, cv::Scalar(0)));
    } catch (const std::invalid_argument &) {
        threw = true;
    }
    assert_true(threw);
    c.set_frame(cv::Mat()); // clears
    c.describe(10, 10, 60, 60, out.data());
    assert_true(zeros());
}

// Two "people": red shirt over blue trousers, and blue over grey; the same
// person moved and lit a little differently stays close, the other does not.
void test_tells_people_apart(void **)
{
    cv::Mat img(240, 320, CV_8UC3, cv::Scalar(90, 90, 90));
    auto person = [&](int x, int y, cv::Scalar top, cv::Scalar bottom) {
        cv::rectangle(img, cv::Rect(x, y, 40, 50), top, cv::FILLED);
        cv::rectangle(img, cv::Rect(x, y + 50, 40, 50), bottom, cv::FILLED);
    };
    person(20, 20, {30, 30, 200}, {160, 60, 30});
    person(120, 20, {40, 40, 210}, {170, 70, 40}); // the same clothes
    person(220, 20, {170, 60, 30}, {120, 120, 120});
    gtk::IntegralColour c;
    c.set_frame(img);
    std::vector<float> a(c.length()), b(c.length()), o(c.length());
    c.describe(20, 20, 40, 100, a.data());
    c.describe(121, 22, 40, 98, b.data());
    c.describe(220, 20, 40, 100, o.data());
    assert_true(cosine(a, b) > 0.9);
    assert_true(cosine(a, o) < 0.5);
}

} // namespace

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_length_and_bins),
        cmocka_unit_test(test_reference),
        cmocka_unit_test(test_degenerate),
        cmocka_unit_test(test_tells_people_apart),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
