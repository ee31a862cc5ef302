#include "colour.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

namespace gtk {

namespace {

void check(const ColourParams &p)
{
    if (p.downscale < 1 || p.downscale > 16 || p.hue_bins < 1 || p.hue_bins > 180 || p.sat_levels < 1 ||
        p.sat_levels > 64 || p.grey_levels < 1 || p.grey_levels > 64 || p.sat_min < 0 || p.sat_min > 255 ||
        p.stripes < 1 || p.stripes > 16 || !(p.margin >= 0.0f && p.margin < 0.5f))
        throw std::invalid_argument("ColourParams out of range");
}

// The reduced image and its HSV form, as set_frame and the reference use it.
void to_hsv(const cv::Mat &bgr, int downscale, cv::Mat &small, cv::Mat &hsv)
{
    if (downscale == 1)
        small = bgr;
    else
        cv::resize(bgr, small, cv::Size(std::max(1, bgr.cols / downscale), std::max(1, bgr.rows / downscale)), 0, 0,
                   cv::INTER_AREA);
    cv::cvtColor(small, hsv, cv::COLOR_BGR2HSV);
}

struct Span {
    int x0, x1, y0, y1;   // reduced-image pixels, half-open
};

// The box's central columns in reduced pixels; false when empty.
bool box_span(float x, float y, float w, float h, int W, int H, const ColourParams &p, Span &s)
{
    const float d = (float)p.downscale;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(w) || !std::isfinite(h) || !(w > 0) || !(h > 0))
        return false;
    const float cx0 = (x + p.margin * w) / d, cx1 = (x + (1.0f - p.margin) * w) / d;
    s.x0 = (int)std::lround(std::max(cx0, 0.0f));
    s.x1 = (int)std::lround(std::min(cx1, (float)W));
    s.y0 = (int)std::lround(std::max(y / d, 0.0f));
    s.y1 = (int)std::lround(std::min((y + h) / d, (float)H));
    return s.x1 > s.x0 && s.y1 > s.y0;
}

void normalise(float *out, int n)
{
    double ss = 0.0;
    for (int i = 0; i < n; i++)
        ss += (double)out[i] * out[i];
    if (ss <= 0.0)
        return;
    const double inv = 1.0 / std::sqrt(ss);
    for (int i = 0; i < n; i++)
        out[i] = (float)(out[i] * inv);
}

int bin_with(const ColourParams &p, int h, int s, int v)
{
    if (s < p.sat_min)
        return p.hue_bins * p.sat_levels + std::min(v * p.grey_levels / 256, p.grey_levels - 1);
    const int hb = std::min(h * p.hue_bins / 180, p.hue_bins - 1);
    const int sb = std::min((s - p.sat_min) * p.sat_levels / (256 - p.sat_min), p.sat_levels - 1);
    return hb * p.sat_levels + sb;
}

} // namespace

IntegralColour::IntegralColour(ColourParams p) : p_(p)
{
    check(p_);
    bins_ = p_.hue_bins * p_.sat_levels + p_.grey_levels;
}

int IntegralColour::bin_of(int h, int s, int v) const
{
    return bin_with(p_, h, s, v);
}

void IntegralColour::set_frame(const cv::Mat &bgr)
{
    if (bgr.empty()) {
        w_ = h_ = 0;
        integ_.clear();
        return;
    }
    if (bgr.type() != CV_8UC3)
        throw std::invalid_argument("IntegralColour::set_frame needs an 8-bit BGR image");
    to_hsv(bgr, p_.downscale, small_, hsv_);
    w_ = hsv_.cols;
    h_ = hsv_.rows;
    const size_t B = (size_t)bins_, stride = (size_t)(w_ + 1) * B;
    integ_.assign((size_t)(h_ + 1) * stride, 0u);
    std::vector<uint32_t> row(stride);
    for (int y = 0; y < h_; y++) {
        const cv::Vec3b *px = hsv_.ptr<cv::Vec3b>(y);
        std::fill(row.begin(), row.begin() + B, 0u);
        // running sums along the row, then add the row above
        for (int x = 0; x < w_; x++) {
            const uint32_t *prev = &row[(size_t)x * B];
            uint32_t *cur = &row[(size_t)(x + 1) * B];
            std::copy(prev, prev + B, cur);
            cur[bin_with(p_, px[x][0], px[x][1], px[x][2])]++;
        }
        const uint32_t *above = &integ_[(size_t)y * stride];
        uint32_t *out = &integ_[(size_t)(y + 1) * stride];
        for (size_t i = 0; i < stride; i++)
            out[i] = above[i] + row[i];
    }
}

void IntegralColour::describe(float x, float y, float w, float h, float *out) const
{
    const int n = length();
    std::fill(out, out + n, 0.0f);
    Span s;
    if (integ_.empty() || !box_span(x, y, w, h, w_, h_, p_, s))
        return;
    const size_t B = (size_t)bins_, stride = (size_t)(w_ + 1) * B;
    for (int k = 0; k < p_.stripes; k++) {
        const int y0 = s.y0 + (s.y1 - s.y0) * k / p_.stripes, y1 = s.y0 + (s.y1 - s.y0) * (k + 1) / p_.stripes;
        if (y1 <= y0)
            continue;
        const uint32_t *a = &integ_[(size_t)y0 * stride + (size_t)s.x0 * B];
        const uint32_t *b = &integ_[(size_t)y0 * stride + (size_t)s.x1 * B];
        const uint32_t *c = &integ_[(size_t)y1 * stride + (size_t)s.x0 * B];
        const uint32_t *d = &integ_[(size_t)y1 * stride + (size_t)s.x1 * B];
        for (size_t i = 0; i < B; i++)
            out[(size_t)k * B + i] = (float)(d[i] - b[i] - c[i] + a[i]);
    }
    normalise(out, n);
}

void reference_colour(const cv::Mat &bgr, float x, float y, float w, float h, const ColourParams &p, float *out)
{
    check(p);
    const int B = p.hue_bins * p.sat_levels + p.grey_levels, n = p.stripes * B;
    std::fill(out, out + n, 0.0f);
    cv::Mat small, hsv;
    to_hsv(bgr, p.downscale, small, hsv);
    Span s;
    if (!box_span(x, y, w, h, hsv.cols, hsv.rows, p, s))
        return;
    for (int k = 0; k < p.stripes; k++) {
        const int y0 = s.y0 + (s.y1 - s.y0) * k / p.stripes, y1 = s.y0 + (s.y1 - s.y0) * (k + 1) / p.stripes;
        for (int yy = y0; yy < y1; yy++)
            for (int xx = s.x0; xx < s.x1; xx++) {
                const cv::Vec3b v = hsv.at<cv::Vec3b>(yy, xx);
                out[k * B + bin_with(p, v[0], v[1], v[2])] += 1.0f;
            }
    }
    normalise(out, n);
}

} // namespace gtk
