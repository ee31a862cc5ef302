// Integral-histogram HoG descriptors; see hog.hpp for the definition.
#include "hog.hpp"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

namespace gtk {

namespace {

constexpr double kFlatNorm = 1e-3;  // raw L2 norm below this: flat patch, zeros
constexpr double kHysClip = 0.2;    // L2-Hys clipping threshold
constexpr int kStripWidth = 128;    // columns per strip of the integral pass

// Orientation binning of a run of pixels, shared by the integral and the
// reference paths: that is the descriptor's per-pixel definition. Magnitude
// and angle come from cv::magnitude and cv::phase (SIMD; phase is OpenCV's
// polynomial atan2, about 0.01 degree, in [0, 360]); pixel k then gives
// c0[k] to bin b[k] and c1[k] to bin (b[k] + 1) mod bins. Flat or
// non-finite gradients contribute nothing.
struct Binner {
    int bins;
    bool sgn;
    float inv_width;  // bins per degree

    explicit Binner(const HogParams &p)
        : bins(p.bins), sgn(p.signed_gradient),
          inv_width((float)p.bins / (p.signed_gradient ? 360.f : 180.f)) {}

    int next(int b0) const { return b0 + 1 == bins ? 0 : b0 + 1; }

    // gx, gy, mag, ang: n floats each (mag, ang are scratch).
    void run(const float *gx, const float *gy, int n, float *mag, float *ang, uint16_t *b,
             float *c0, float *c1) const
    {
        if (n <= 0)
            return;
        const cv::Mat mx(1, n, CV_32F, const_cast<float *>(gx)), my(1, n, CV_32F, const_cast<float *>(gy));
        cv::Mat mm(1, n, CV_32F, mag), ma(1, n, CV_32F, ang);
        cv::magnitude(mx, my, mm);
        cv::phase(mx, my, ma, true);
        const float fold = sgn ? 360.f : 180.f;
        for (int k = 0; k < n; ++k) {
            float m = mag[k];
            m = std::min(std::max(0.f, m), FLT_MAX);  // NaN -> 0
            float a = std::min(std::max(0.f, ang[k]), 360.f);  // NaN -> 0
            a -= fold * (float)(a >= fold);  // [0, fold]; exact, branch-free
            const float pos = a * inv_width;  // [0, bins]
            int i = (int)pos;
            const float f = std::min(std::max(pos - (float)i, 0.f), 1.f);
            i = i >= bins ? 0 : i;  // a == fold: bin 0, f == 0
            b[k] = (uint16_t)i;
            c1[k] = m * f;
            c0[k] = m - c1[k];
        }
    }
};

void check_params(const HogParams &p)
{
    if (p.cells_x < 1 || p.cells_x > 64 || p.cells_y < 1 || p.cells_y > 64 || p.bins < 1 ||
        p.bins > 360 || (long)p.cells_x * p.cells_y * p.bins > 65536)
        throw std::invalid_argument("gtk::HogParams: need 1 <= cells_x, cells_y <= 64, "
                                    "1 <= bins <= 360, length <= 65536");
}

// Grey float copy of src (or of a region of it).
cv::Mat to_gray_float(const cv::Mat &src)
{
    const int depth = src.depth(), cn = src.channels();
    if (depth != CV_8U && depth != CV_16U && depth != CV_32F)
        throw std::invalid_argument("gtk hog: image depth must be CV_8U, CV_16U or CV_32F");
    if (cn != 1 && cn != 3 && cn != 4)
        throw std::invalid_argument("gtk hog: image must have 1, 3 or 4 channels");
    cv::Mat gray;
    if (cn == 3)
        cv::cvtColor(src, gray, cv::COLOR_BGR2GRAY);
    else if (cn == 4)
        cv::cvtColor(src, gray, cv::COLOR_BGRA2GRAY);
    else
        gray = src;
    cv::Mat f;
    gray.convertTo(f, CV_32F);
    return f;
}

// The box in whole pixels, clipped to a W x H image; false when it is empty.
struct PixBox {
    int x0, x1, y0, y1;
};

bool clip_box(float x, float y, float w, float h, int W, int H, PixBox &b)
{
    if (W <= 0 || H <= 0)
        return false;
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(w) || !std::isfinite(h))
        return false;
    const double fx0 = std::max((double)x, 0.0), fx1 = std::min((double)x + (double)w, (double)W);
    const double fy0 = std::max((double)y, 0.0), fy1 = std::min((double)y + (double)h, (double)H);
    if (!(fx1 > fx0) || !(fy1 > fy0) || (fx1 - fx0) * (fy1 - fy0) < 1.0)
        return false;
    b.x0 = (int)std::floor(fx0 + 0.5);
    b.x1 = (int)std::floor(fx1 + 0.5);
    b.y0 = (int)std::floor(fy0 + 0.5);
    b.y1 = (int)std::floor(fy1 + 0.5);
    return b.x1 > b.x0 && b.y1 > b.y0;
}

inline int cell_edge(int lo, int hi, int i, int n)
{
    return lo + (int)(((long long)(hi - lo) * i) / n);
}

// L2-Hys over the whole descriptor, in place; raw values are >= 0.
void l2hys(float *v, int len)
{
    double s = 0.0;
    for (int k = 0; k < len; ++k)
        s += (double)v[k] * v[k];
    const double n = std::sqrt(s);
    if (!(n >= kFlatNorm)) {
        std::fill(v, v + len, 0.f);
        return;
    }
    double s2 = 0.0;
    for (int k = 0; k < len; ++k) {
        const double u = std::min((double)v[k] / n, kHysClip);
        v[k] = (float)u;
        s2 += u * u;
    }
    const double inv = 1.0 / std::sqrt(s2);  // s2 > 0: some v[k] > 0
    for (int k = 0; k < len; ++k)
        v[k] = (float)((double)v[k] * inv);
}

} // namespace

int hog_length(const HogParams &p)
{
    return p.cells_x * p.cells_y * p.bins;
}

IntegralHog::IntegralHog(HogParams p) : p_(p)
{
    check_params(p_);
    len_ = hog_length(p_);
}

void IntegralHog::set_frame(const cv::Mat &img)
{
    const cv::Mat g = img.empty() ? cv::Mat() : to_gray_float(img);  // may throw: keep the old frame
    w_ = h_ = 0;  // no frame until the integrals are complete
    if (g.empty()) {
        integ_.clear();
        return;
    }
    const int W = g.cols, H = g.rows, B = p_.bins;
    cv::copyMakeBorder(g, gray_, 1, 1, 1, 1, cv::BORDER_REPLICATE);
    const size_t npix = (size_t)W * H;
    pix_bin_.resize(npix);
    pix_c0_.resize(npix);
    pix_c1_.resize(npix);
    // Column strips of fixed width (not tied to the thread count, so the
    // rounding, hence the result, is the same however many threads run).
    const int sw = kStripWidth, ns = (W + sw - 1) / sw;
    strip_tot_.assign((size_t)H * ns * B, 0.0);
    const size_t stride = (size_t)(W + 1) * B;  // doubles per integral row
    integ_.resize(stride * (H + 1));
    double *I = integ_.data();

    // Pass 1, rows in parallel: each pixel's gradient, bin and weights, and
    // each row's per-bin total within each strip.
    const Binner bin(p_);
    const cv::Mat &P = gray_;
    uint16_t *pb = pix_bin_.data();
    float *p0 = pix_c0_.data(), *p1 = pix_c1_.data();
    double *tot = strip_tot_.data();
    cv::parallel_for_(cv::Range(0, H), [&](const cv::Range &r) {
        std::vector<float> scratch((size_t)W * 4);
        float *gx = scratch.data(), *gy = gx + W, *mag = gy + W, *ang = mag + W;
        for (int y = r.start; y < r.end; ++y) {
            const float *up = P.ptr<float>(y) + 1;
            const float *mid = P.ptr<float>(y + 1) + 1;
            const float *dn = P.ptr<float>(y + 2) + 1;
            const size_t o = (size_t)y * W;
            for (int x = 0; x < W; ++x) {
                gx[x] = mid[x + 1] - mid[x - 1];
                gy[x] = dn[x] - up[x];
            }
            bin.run(gx, gy, W, mag, ang, pb + o, p0 + o, p1 + o);
            for (int s = 0; s < ns; ++s) {
                double *t = tot + ((size_t)y * ns + s) * B;
                const int x1 = std::min(W, (s + 1) * sw);
                for (int x = s * sw; x < x1; ++x) {
                    const int b0 = pb[o + x];
                    t[b0] += p0[o + x];
                    t[bin.next(b0)] += p1[o + x];
                }
            }
        }
    });
    // Pass 2, strips in parallel: I(y + 1, x + 1) = I(y, x + 1) + running
    // row sum, the running sum starting from the row's totals left of the
    // strip. Each integral value is written once.
    std::fill(I, I + stride, 0.0);  // row 0
    for (int y = 1; y <= H; ++y)
        std::fill(I + stride * y, I + stride * y + B, 0.0);  // column 0
    cv::parallel_for_(cv::Range(0, ns), [&](const cv::Range &r) {
        std::vector<double> rsv((size_t)B);
        double *rs = rsv.data();
        for (int s = r.start; s < r.end; ++s) {
            const int x0 = s * sw, x1 = std::min(W, (s + 1) * sw);
            for (int y = 0; y < H; ++y) {
                std::fill(rs, rs + B, 0.0);
                for (int q = 0; q < s; ++q) {
                    const double *t = tot + ((size_t)y * ns + q) * B;
                    for (int b = 0; b < B; ++b)
                        rs[b] += t[b];
                }
                const size_t o = (size_t)y * W;
                double *d = I + stride * (size_t)(y + 1) + (size_t)(x0 + 1) * B;
                const double *u = d - stride;
                for (int x = x0; x < x1; ++x, d += B, u += B) {
                    const int b0 = pb[o + x];
                    rs[b0] += p0[o + x];
                    rs[bin.next(b0)] += p1[o + x];
                    for (int b = 0; b < B; ++b)
                        d[b] = u[b] + rs[b];
                }
            }
        }
    });
    w_ = W;
    h_ = H;
}

void IntegralHog::describe(float x, float y, float w, float h, float *out) const
{
    PixBox b;
    if (!clip_box(x, y, w, h, w_, h_, b)) {
        std::fill(out, out + len_, 0.f);
        return;
    }
    const int B = p_.bins, cx = p_.cells_x, cy = p_.cells_y;
    const size_t stride = (size_t)(w_ + 1) * B;
    const double *I = integ_.data();
    int xe[65], ye[65];
    for (int i = 0; i <= cx; ++i)
        xe[i] = cell_edge(b.x0, b.x1, i, cx);
    for (int j = 0; j <= cy; ++j)
        ye[j] = cell_edge(b.y0, b.y1, j, cy);
    float *o = out;
    for (int j = 0; j < cy; ++j) {
        const double *top = I + stride * (size_t)ye[j];
        const double *bot = I + stride * (size_t)ye[j + 1];
        for (int i = 0; i < cx; ++i) {
            const size_t l = (size_t)xe[i] * B, r = (size_t)xe[i + 1] * B;
            for (int k = 0; k < B; ++k) {
                const double s = bot[r + k] - bot[l + k] - top[r + k] + top[l + k];
                o[k] = s > 0.0 ? (float)s : 0.f;  // rounding can leave -1e-9
            }
            o += B;
        }
    }
    l2hys(out, len_);
}

void IntegralHog::describe_batch(const gentrack_rect *boxes, uint32_t n, float *out) const
{
    for (uint32_t i = 0; i < n; ++i)
        describe(boxes[i].x, boxes[i].y, boxes[i].w, boxes[i].h, out + (size_t)i * len_);
}

size_t IntegralHog::memory_bytes() const
{
    return integ_.capacity() * sizeof(double) + gray_.total() * gray_.elemSize() +
           pix_bin_.capacity() * sizeof(uint16_t) +
           (pix_c0_.capacity() + pix_c1_.capacity()) * sizeof(float) +
           strip_tot_.capacity() * sizeof(double);
}

int integral_hog_describe_fn(void *user, const gentrack_rect *boxes, uint32_t n, float *out)
{
    const auto *hog = static_cast<const IntegralHog *>(user);
    if (!hog || hog->width() <= 0 || hog->height() <= 0)
        return -1;
    if (n > 0 && (!boxes || !out))
        return -1;
    hog->describe_batch(boxes, n, out);
    return 0;
}

void reference_describe(const cv::Mat &img, float x, float y, float w, float h,
                        const HogParams &p, float *out)
{
    check_params(p);
    const int len = hog_length(p);
    PixBox b;
    if (img.empty() || !clip_box(x, y, w, h, img.cols, img.rows, b)) {
        std::fill(out, out + len, 0.f);
        return;
    }
    const int W = img.cols, H = img.rows;
    // Crop the box plus a 1-pixel margin, as far as the image goes; beyond
    // it, replicate the edge (clamped coordinates), like the full-frame path.
    const int ox = std::max(b.x0 - 1, 0), oy = std::max(b.y0 - 1, 0);
    const int ex = std::min(b.x1 + 1, W), ey = std::min(b.y1 + 1, H);
    const cv::Mat crop = to_gray_float(img(cv::Rect(ox, oy, ex - ox, ey - oy)));
    auto at = [&](int px, int py) {
        px = std::min(std::max(px, 0), W - 1);
        py = std::min(std::max(py, 0), H - 1);
        return crop.at<float>(py - oy, px - ox);
    };
    int xe[65], ye[65];
    for (int i = 0; i <= p.cells_x; ++i)
        xe[i] = cell_edge(b.x0, b.x1, i, p.cells_x);
    for (int j = 0; j <= p.cells_y; ++j)
        ye[j] = cell_edge(b.y0, b.y1, j, p.cells_y);
    const Binner bin(p);
    std::vector<double> hist((size_t)len, 0.0);
    const int bw = b.x1 - b.x0;
    std::vector<float> gx((size_t)bw), gy((size_t)bw), mag((size_t)bw), ang((size_t)bw), c0((size_t)bw),
        c1((size_t)bw);
    std::vector<uint16_t> b0((size_t)bw);
    for (int j = 0; j < p.cells_y; ++j)
        for (int py = ye[j]; py < ye[j + 1]; ++py) {
            for (int px = b.x0; px < b.x1; ++px) {
                gx[(size_t)(px - b.x0)] = at(px + 1, py) - at(px - 1, py);
                gy[(size_t)(px - b.x0)] = at(px, py + 1) - at(px, py - 1);
            }
            bin.run(gx.data(), gy.data(), bw, mag.data(), ang.data(), b0.data(), c0.data(), c1.data());
            for (int i = 0; i < p.cells_x; ++i) {
                double *c = &hist[(size_t)(j * p.cells_x + i) * p.bins];
                for (int px = xe[i]; px < xe[i + 1]; ++px) {
                    const size_t k = (size_t)(px - b.x0);
                    c[b0[k]] += c0[k];
                    c[bin.next(b0[k])] += c1[k];
                }
            }
        }
    // L2-Hys in double, written out independently of l2hys().
    double s = 0.0;
    for (double v : hist)
        s += v * v;
    if (!(std::sqrt(s) >= kFlatNorm)) {
        std::fill(out, out + len, 0.f);
        return;
    }
    const double n = std::sqrt(s);
    double s2 = 0.0;
    for (double &v : hist) {
        v = std::min(v / n, kHysClip);
        s2 += v * v;
    }
    const double n2 = std::sqrt(s2);
    for (int k = 0; k < len; ++k)
        out[k] = (float)(hist[(size_t)k] / n2);
}

int cv_hog_length()
{
    static const cv::HOGDescriptor hog;  // 64x128 window, 16/8/8 px, 9 bins
    return (int)hog.getDescriptorSize();
}

void cv_hog_describe(const cv::Mat &img, float x, float y, float w, float h, float *out)
{
    static const cv::HOGDescriptor hog;
    const int len = (int)hog.getDescriptorSize();
    PixBox b;
    if (img.empty() || !clip_box(x, y, w, h, img.cols, img.rows, b)) {
        std::fill(out, out + len, 0.f);
        return;
    }
    const cv::Mat roi = img(cv::Rect(b.x0, b.y0, b.x1 - b.x0, b.y1 - b.y0));
    cv::Mat gray;
    if (roi.channels() == 3)
        cv::cvtColor(roi, gray, cv::COLOR_BGR2GRAY);
    else if (roi.channels() == 4)
        cv::cvtColor(roi, gray, cv::COLOR_BGRA2GRAY);
    else if (roi.channels() == 1)
        gray = roi;
    else
        throw std::invalid_argument("gtk::cv_hog_describe: image must have 1, 3 or 4 channels");
    cv::Mat g8;
    if (gray.depth() == CV_8U)
        g8 = gray;
    else if (gray.depth() == CV_16U)
        gray.convertTo(g8, CV_8U, 1.0 / 257.0);
    else
        gray.convertTo(g8, CV_8U);  // float: assumed 0..255
    cv::Mat win;
    cv::resize(g8, win, hog.winSize, 0, 0, cv::INTER_LINEAR);
    std::vector<float> d;
    hog.compute(win, d);
    if ((int)d.size() != len) {
        std::fill(out, out + len, 0.f);
        return;
    }
    std::memcpy(out, d.data(), sizeof(float) * (size_t)len);
}

} // namespace gtk
