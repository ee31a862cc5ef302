// Timing of the HoG descriptors on a random 1920x1080 frame: IntegralHog
// (set_frame once, then describe per box), the brute-force reference, and the
// cv::HOGDescriptor baseline. Informational; it asserts nothing.
//
//   gentrack-hog-bench [--width W] [--height H] [--boxes N] [--threads T]
#include "hog.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/objdetect.hpp>

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0)
{
    return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

} // namespace

int main(int argc, char **argv)
{
    int W = 1920, H = 1080, nboxes = 3000, threads = -1;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        const int v = std::atoi(argv[i + 1]);
        if (a == "--width") W = v;
        else if (a == "--height") H = v;
        else if (a == "--boxes") nboxes = v;
        else if (a == "--threads") threads = v;
        else {
            std::fprintf(stderr, "usage: %s [--width W] [--height H] [--boxes N] [--threads T]\n", argv[0]);
            return 2;
        }
    }
    if (threads >= 0)
        cv::setNumThreads(threads);
    std::printf("frame %dx%d BGR random, %d boxes, OpenCV threads %d\n", W, H, nboxes, cv::getNumThreads());

    cv::Mat img(H, W, CV_8UC3);
    cv::RNG rng(2024);
    rng.fill(img, cv::RNG::UNIFORM, 0, 256);

    // Person-like boxes (aspect ~0.4), 20..240 px wide, some past the border.
    std::vector<gentrack_rect> boxes((size_t)nboxes);
    for (auto &b : boxes) {
        b.w = rng.uniform(20.f, 240.f);
        b.h = b.w * rng.uniform(2.0f, 3.0f);
        b.x = rng.uniform(-0.2f * b.w, W - 0.8f * b.w);
        b.y = rng.uniform(-0.2f * b.h, H - 0.8f * b.h);
    }
    double mean_area = 0;
    for (const auto &b : boxes)
        mean_area += (double)b.w * b.h / nboxes;

    gtk::IntegralHog hog;
    const int L = hog.length();
    std::vector<double> t_set;
    for (int r = 0; r < 12; ++r) {
        const auto t0 = Clock::now();
        hog.set_frame(img);
        if (r >= 2)  // first calls allocate and start the thread pool
            t_set.push_back(ms_since(t0));
    }
    std::printf("IntegralHog::set_frame: %.2f ms median (%.0f MB held: integrals and scratch)\n", median(t_set),
                hog.memory_bytes() / 1048576.0);

    std::vector<float> out((size_t)nboxes * L);
    std::vector<double> t_batch;
    for (int r = 0; r < 20; ++r) {
        const auto t0 = Clock::now();
        hog.describe_batch(boxes.data(), (uint32_t)nboxes, out.data());
        t_batch.push_back(ms_since(t0));
    }
    const double us_box = median(t_batch) * 1e3 / nboxes;
    std::printf("IntegralHog::describe:  %.3f us/box (length %d, mean box %.0f px^2), batch of %d: %.3f ms\n",
                us_box, L, mean_area, nboxes, median(t_batch));

    const int nref = std::min(nboxes, 300);
    std::vector<float> ref((size_t)L);
    auto t0 = Clock::now();
    for (int i = 0; i < nref; ++i)
        gtk::reference_describe(img, boxes[i].x, boxes[i].y, boxes[i].w, boxes[i].h, gtk::HogParams{},
                                ref.data());
    const double us_ref = ms_since(t0) * 1e3 / nref;
    std::printf("reference_describe:     %.1f us/box\n", us_ref);

    const int ncv = std::min(nboxes, 300);
    std::vector<float> cvd((size_t)gtk::cv_hog_length());
    gtk::cv_hog_describe(img, boxes[0].x, boxes[0].y, boxes[0].w, boxes[0].h, cvd.data());  // warm-up
    t0 = Clock::now();
    for (int i = 0; i < ncv; ++i)
        gtk::cv_hog_describe(img, boxes[i].x, boxes[i].y, boxes[i].w, boxes[i].h, cvd.data());
    const double us_cv = ms_since(t0) * 1e3 / ncv;
    std::printf("cv_hog_describe:        %.1f us/box (cv::HOGDescriptor 64x128, length %d)\n", us_cv,
                gtk::cv_hog_length());

    // cv::HOGDescriptor::compute alone on a ready 64x128 grey window.
    {
        const cv::HOGDescriptor h;
        cv::Mat win(h.winSize, CV_8UC1);
        rng.fill(win, cv::RNG::UNIFORM, 0, 256);
        std::vector<float> d;
        h.compute(win, d);
        const int nc = 500;
        const auto tc = Clock::now();
        for (int i = 0; i < nc; ++i)
            h.compute(win, d);
        std::printf("  of which HOGDescriptor::compute on a ready window: %.1f us\n", ms_since(tc) * 1e3 / nc);
    }

    // One tracker frame: detections + (pso_iterations + 1) particle calls.
    const int pso_iterations = 5, calls = pso_iterations + 2;
    const double frame_integral = median(t_set) + us_box * 1e-3 * nboxes * calls;
    const double frame_cv = us_cv * 1e-3 * nboxes * calls;
    std::printf("per frame with %d calls of %d boxes: integral %.1f ms, cv::HOGDescriptor %.0f ms (x%.0f)\n",
                calls, nboxes, frame_integral, frame_cv, frame_cv / frame_integral);
    return 0;
}
