// The occupancy grid's two-pass labelling (eq.11) against OpenCV's
// cv::connectedComponentsWithStats (8-connectivity) on the grids the tracker
// builds: for every frame of a MOTChallenge sequence, its detections stand in
// for the tracks' boxes, inflated by grid_inflate (0.25) on a grid of
// grid_cell-pixel cells (8), as gentrack_cluster_build marks them. Both get
// the same cells (OpenCV a CV_8U image of the grid, built outside the timer)
// and must find the same number of components; the times are medians over
// the frames. Informational; it prints one line per labeller.
//
//   gentrack-grid-bench --seq DIR [--cell N] [--inflate F] [--repeat R]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

extern "C" {
#include "arena.h"
#include "grid.h"
}

namespace {

using Clock = std::chrono::steady_clock;

double median(std::vector<double> v)
{
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
}

int ini_int(const std::string &path, const std::string &key)
{
    std::ifstream f(path);
    std::string line;
    while (std::getline(f, line)) {
        const auto eq = line.find('=');
        if (eq != std::string::npos && line.substr(0, eq).find(key) == 0)
            return std::atoi(line.c_str() + eq + 1);
    }
    std::fprintf(stderr, "gentrack-grid-bench: %s: no %s\n", path.c_str(), key.c_str());
    std::exit(1);
}

} // namespace

int main(int argc, char **argv)
{
    std::string seq;
    uint32_t cell = 8;
    float inflate = 0.25f;
    int repeat = 5;
    for (int i = 1; i + 1 < argc; i += 2) {
        const std::string a = argv[i];
        if (a == "--seq") seq = argv[i + 1];
        else if (a == "--cell") cell = (uint32_t)std::atoi(argv[i + 1]);
        else if (a == "--inflate") inflate = (float)std::atof(argv[i + 1]);
        else if (a == "--repeat") repeat = std::atoi(argv[i + 1]);
        else {
            std::fprintf(stderr, "usage: gentrack-grid-bench --seq DIR [--cell N] [--inflate F] [--repeat R]\n");
            return 2;
        }
    }
    if (seq.empty() || cell == 0 || repeat < 1) {
        std::fprintf(stderr, "usage: gentrack-grid-bench --seq DIR [--cell N] [--inflate F] [--repeat R]\n");
        return 2;
    }
    const std::string info = seq + "/seqinfo.ini";
    const int W = ini_int(info, "imWidth"), H = ini_int(info, "imHeight"), N = ini_int(info, "seqLength");
    std::vector<std::vector<gentrack_box>> frames((size_t)N);
    {
        std::ifstream f(seq + "/det/det.txt");
        std::string line;
        while (std::getline(f, line)) {
            std::replace(line.begin(), line.end(), ',', ' ');
            std::istringstream in(line);
            double fr, id, x, y, w, h;
            if (in >> fr >> id >> x >> y >> w >> h && fr >= 1 && fr <= N && w > 0 && h > 0)
                frames[(size_t)fr - 1].push_back({(float)(x + w / 2), (float)(y + h / 2), (float)w, (float)h});
        }
    }

    gentrack_layout l;
    gentrack_grid g;
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_SIZE, nullptr, 0);
    gentrack_grid_layout(&l, &g, (uint32_t)W, (uint32_t)H, cell);
    const size_t need = gentrack_layout_end(&l);
    if (l.overflow || need == 0) {
        std::fprintf(stderr, "gentrack-grid-bench: the grid does not fit (cell %u)\n", cell);
        return 1;
    }
    std::vector<uint64_t> mem((need + 7) / 8);
    gentrack_layout_begin(&l, GENTRACK_LAYOUT_PLACE, mem.data(), need);
    gentrack_grid_layout(&l, &g, (uint32_t)W, (uint32_t)H, cell);

    std::vector<double> ours, cv_ms;
    double cells_set = 0, comps = 0;
    cv::Mat img((int)g.rows, (int)g.cols, CV_8U), labels, stats, centroids;
    for (int r = 0; r < repeat; r++) {
        for (const auto &boxes : frames) {
            gentrack_grid_clear(&g);
            for (const auto &b : boxes)
                (void)gentrack_grid_mark_box(&g, &b, inflate);
            for (uint32_t y = 0; y < g.rows; y++)
                for (uint32_t x = 0; x < g.cols; x++)
                    img.at<uint8_t>((int)y, (int)x) = (uint8_t)(gentrack_grid_get(&g, x, y) ? 255 : 0);
            auto t0 = Clock::now();
            const uint32_t n = gentrack_grid_label(&g);
            ours.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
            t0 = Clock::now();
            const int m = cv::connectedComponentsWithStats(img, labels, stats, centroids, 8, CV_16U);
            cv_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
            if ((int)n != m - 1) {
                std::fprintf(stderr, "gentrack-grid-bench: %u components, OpenCV %d\n", n, m - 1);
                return 1;
            }
            if (r == 0) {
                cells_set += cv::countNonZero(img);
                comps += n;
            }
        }
    }
    const double nf = (double)frames.size();
    std::printf("grid %ux%u cells of %u px, %.0f cells set and %.1f components per frame (mean), %zu frames x %d\n",
                g.cols, g.rows, cell, cells_set / nf, comps / nf, frames.size(), repeat);
    std::printf("gentrack_grid_label                 median %.4f ms\n", median(ours));
    std::printf("cv::connectedComponentsWithStats    median %.4f ms   (%.1fx gentrack's time)\n", median(cv_ms),
                median(cv_ms) / median(ours));
    return 0;
}
