// Histogram-of-oriented-gradient appearance descriptors for the tracker's
// optional appearance callback (gentrack_describe_fn).
//
// The library asks, per frame, for descriptors of thousands of boxes (every
// particle of every track, pso_iterations + 2 calls per frame). IntegralHog
// therefore does the per-pixel work once per frame (set_frame) and reads any
// box's descriptor from integral orientation histograms in
// O(cells_x * cells_y * bins), independent of the box size.
//
// Descriptor definition (shared by IntegralHog and reference_describe):
//  * Grey: BGR/BGRA via cv::cvtColor, then float; grey levels as given
//    (0..255 for 8-bit input, 0..65535 for 16-bit, unchanged for float).
//  * Gradient: centred differences [-1, 0, 1] (as HOG; no Sobel smoothing),
//    gx = I(x+1, y) - I(x-1, y), gy = I(x, y+1) - I(x, y-1), y pointing down.
//    At the image border the image is extended by replicating its edge pixels
//    (so the first column has gx = I(1, y) - I(0, y)). A box's pixels always
//    use their real neighbours in the full image, wherever the box is.
//  * Magnitude m = sqrt(gx^2 + gy^2) (cv::magnitude); orientation
//    atan2(gy, gx) in degrees (cv::phase: OpenCV's polynomial, error about
//    0.01 degree), folded into [0, 180) (unsigned, default) or kept in
//    [0, 360) (signed_gradient).
//  * Linear (soft) orientation binning: bin b is centred on b * 180 / bins
//    (b * 360 / bins when signed), circularly; a pixel at orientation a gives
//    m * (1 - f) to bin floor(a / width) and m * f to the next bin (mod bins),
//    f = the fractional part. Bin 0 is the horizontal gradient (vertical
//    edges); with 9 unsigned bins a vertical gradient (90 degrees) splits
//    between bins 4 and 5.
//  * Box: clipped to the image, then its edges are rounded to whole pixels:
//    X0 = round(max(x, 0)), X1 = round(min(x + w, W)) (same for y; halves
//    round up). A box that is non-finite, wholly outside, of clipped area
//    < 1 px^2, or empty after rounding gives all zeros.
//  * Cells: cells_x by cells_y; column edges X0 + floor((X1 - X0) * i /
//    cells_x), i = 0..cells_x (same for rows), so cells tile the box exactly;
//    a box narrower than cells_x px has some empty (zero) cells.
//  * Layout: cell-major, row of cells by row of cells (top to bottom), left to
//    right inside a row, `bins` values per cell:
//    out[(cy * cells_x + cx) * bins + b]. Length cells_x * cells_y * bins
//    (72 with the defaults: 2 x 4 cells, 9 bins).
//  * Normalisation: over the whole descriptor, L2-Hys: v /= ||v||2, clip each
//    element at 0.2, v /= ||v||2 again. When the raw ||v||2 < 1e-3 grey levels
//    (a flat patch) the descriptor is all zeros. So every element is in
//    [0, 1], and the L2 norm is 1 (or 0): the library's cosine similarity is a
//    plain dot product.
//
// Precision: the integrals are double, one per bin, interleaved (pixel-major,
// the bins of a pixel contiguous, so a box reads (cells_x + 1) * (cells_y + 1)
// runs of `bins` doubles): (W + 1) * (H + 1) * bins doubles, 143 MB for
// 1920x1080 and 9 bins. Float integrals would hold sums up to ~1e8 at 1080p
// with a 24-bit mantissa, i.e. errors of several grey levels per lookup,
// useless for small cells far from the top-left corner. With doubles a cell
// sum is within ~1e-6 of the brute-force sum; after normalisation the
// integral and reference descriptors agree within 1e-6 per element (measured
// <= 7e-7; the residue is mostly cv::phase rounding differently (by up to
// 3e-5 degree) in its SIMD body and its scalar tail, a pixel's position in
// the row differing between the frame and the crop).
//
// Cost: set_frame is O(W * H * bins), mostly writing the integrals (memory
// bandwidth bound; two passes, both split over OpenCV's threads with a
// result independent of the thread count). describe is
// O(cells_x * cells_y * bins), about 1 us per box whatever its size.
// tools/hog_bench.cpp (gentrack-hog-bench) times both against
// cv::HOGDescriptor.
//
// Thread-safety: describe/describe_batch are const and touch no shared
// mutable state; set_frame must not run concurrently with them.
#ifndef GENTRACK_TOOLS_HOG_HPP
#define GENTRACK_TOOLS_HOG_HPP

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "gentrack/gentrack.h"

namespace gtk {

struct HogParams {
    int cells_x = 2;              // cells across the box (>= 1)
    int cells_y = 4;              // cells down the box (>= 1); persons are tall
    int bins = 9;                 // orientation bins per cell (>= 1)
    bool signed_gradient = false; // false: [0, 180); true: [0, 360)
};

// Descriptor length for p: cells_x * cells_y * bins.
int hog_length(const HogParams &p);

class IntegralHog {
public:
    // Throws std::invalid_argument unless 1 <= cells_x, cells_y <= 64,
    // 1 <= bins <= 360 and the length is at most 65536.
    explicit IntegralHog(HogParams p = {});

    // Builds the integral histograms for a frame: CV_8U, CV_16U or CV_32F,
    // 1 (grey), 3 (BGR) or 4 (BGRA) channels; throws std::invalid_argument
    // otherwise. An empty Mat clears the frame (every box then gives zeros).
    // Memory is reused while the frame size stays the same.
    void set_frame(const cv::Mat &bgr_or_gray);

    int length() const { return len_; }
    const HogParams &params() const { return p_; }

    // Writes length() floats for the box (top-left x, y, size w, h in pixels)
    // of the current frame. Zeros before the first set_frame.
    void describe(float x, float y, float w, float h, float *out) const;

    // n boxes, out holds n * length() floats, box after box (the layout of
    // gentrack_describe_fn).
    void describe_batch(const gentrack_rect *boxes, uint32_t n, float *out) const;

    int width() const { return w_; }
    int height() const { return h_; }

    // Bytes held for the frame: integrals and scratch (~170 MB at 1920x1080
    // with 9 bins, ~25 MB at 640x480).
    size_t memory_bytes() const;

private:
    HogParams p_;
    int len_ = 0;
    int w_ = 0, h_ = 0;
    std::vector<double> integ_;   // (h_ + 1) rows, (w_ + 1) columns, bins each
    // per-frame scratch, reused: grey frame padded by 1 px (replicated), each
    // pixel's lower bin and its two weights, row totals per column strip
    cv::Mat gray_;
    std::vector<uint16_t> pix_bin_;
    std::vector<float> pix_c0_, pix_c1_;
    std::vector<double> strip_tot_;
};

// gentrack_describe_fn adapter: user is an IntegralHog *. Returns 0, or -1
// when user is NULL or no frame is set (the tracker then goes motion-only).
int integral_hog_describe_fn(void *user, const gentrack_rect *boxes, uint32_t n, float *out);

// The same descriptor computed directly, for testing: the clipped box is
// cropped with a 1-pixel margin taken from the full image (replicated at the
// image border), gradients and binning are computed on the crop and each
// cell's histogram is summed pixel by pixel. O(box area) per box.
void reference_describe(const cv::Mat &bgr_or_gray, float x, float y, float w, float h,
                        const HogParams &p, float *out);

// Classic baseline with cv::HOGDescriptor, to time against. The clipped box
// is cropped, converted to grey, resized (bilinear) to a 64x128 window and
// described with OpenCV's default person HOG: 8x8-pixel cells, 16x16 blocks
// with an 8-pixel stride (7 x 15 blocks), 9 unsigned bins, square-root gamma
// correction, Gaussian block weighting, trilinear (orientation and spatial)
// interpolation, L2-Hys normalisation per block (clip 0.2). Length
// cv_hog_length() = 3780. Unlike IntegralHog it resizes the box (so scale is
// normalised, but the gradients are those of the resampled crop, with the
// crop border extended by OpenCV instead of the real neighbours), spreads
// each pixel over neighbouring cells, normalises per overlapping block
// rather than once, and works on a 64x128 window whatever the box: its values
// are NOT comparable with IntegralHog's. Input as for set_frame (16-bit
// scaled by 1/257, float taken as 0..255). Empty or wholly outside boxes give
// zeros. It allocates per call and costs ~0.3-0.5 ms per box.
int cv_hog_length();
void cv_hog_describe(const cv::Mat &bgr_or_gray, float x, float y, float w, float h, float *out);

} // namespace gtk

#endif
