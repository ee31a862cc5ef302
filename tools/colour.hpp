// Colour histograms of boxes, from per-frame integral images: the part of
// gentrack-demo's appearance descriptor that tells people apart by their
// clothes (HoG describes shape: two pedestrians have much the same; measured
// on gentrack-sim scenes, the same person 2 s apart against another person in
// the same frame is told apart 90% of the time by HoG alone, 99% by colour).
//
// Definition (every number below is a ColourParams field):
//  * The frame is reduced by `downscale` (cv::resize, INTER_AREA) and
//    converted to HSV (OpenCV's 8-bit ranges: H 0..179, S and V 0..255).
//  * Each pixel falls in one bin. Chromatic pixels (S >= sat_min) by hue
//    (hue_bins equal sectors) and saturation (sat_levels equal steps of
//    sat_min..255); achromatic ones (grey, black, white: hue means nothing)
//    by value (grey_levels equal steps of 0..255). bins() =
//    hue_bins * sat_levels + grey_levels (28 with the defaults).
//  * Box: the central columns (a `margin` of the width left out on each side,
//    where the background shows), split into `stripes` equal horizontal
//    bands (2: upper and lower body); in reduced-image pixels, edges rounded
//    as X0 = round(max(x, 0)), X1 = round(min(x + w, W)); boxes outside, or
//    empty after rounding, give zeros.
//  * Layout: stripe after stripe, bins() counts each; L2-normalised over the
//    whole descriptor (all zeros for an empty box). length() = stripes *
//    bins() (56 with the defaults).
//
// Counts are exact (uint32 integrals). Cost: set_frame O(W * H / downscale^2
// * bins) (measured about 20 ms at 1080p, 3 ms at 640x480), describe
// O(stripes * bins). Memory: (W/d+1)
// * (H/d+1) * bins uint32 (58 MB at 1080p, 9 MB at 640x480).
#ifndef GENTRACK_TOOLS_COLOUR_HPP
#define GENTRACK_TOOLS_COLOUR_HPP

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

namespace gtk {

struct ColourParams {
    int downscale = 2;      // frame reduction before the histograms (>= 1)
    int hue_bins = 8;       // hue sectors of chromatic pixels (>= 1)
    int sat_levels = 3;     // saturation steps of chromatic pixels (>= 1)
    int grey_levels = 4;    // value steps of achromatic pixels (>= 1)
    int sat_min = 48;       // S below this is achromatic (0..255)
    int stripes = 2;        // horizontal bands of the box (>= 1)
    float margin = 1.0f / 6.0f; // share of the width left out on each side, [0, 0.5)
};

class IntegralColour {
public:
    // Throws std::invalid_argument for parameters out of their ranges.
    explicit IntegralColour(ColourParams p = {});

    // A BGR frame (CV_8UC3); an empty Mat clears the frame (every box then
    // gives zeros). Throws std::invalid_argument for another type.
    void set_frame(const cv::Mat &bgr);

    int bins() const { return bins_; }
    int length() const { return p_.stripes * bins_; }

    // length() floats for the box (top-left x, y, size w, h in frame pixels).
    void describe(float x, float y, float w, float h, float *out) const;

    // The bin of one HSV pixel (exposed for the tests).
    int bin_of(int h, int s, int v) const;

    size_t memory_bytes() const { return integ_.size() * sizeof(uint32_t); }

private:
    ColourParams p_;
    int bins_ = 0;
    int w_ = 0, h_ = 0;             // reduced frame size
    std::vector<uint32_t> integ_;   // (h_ + 1) x (w_ + 1) x bins_, pixel-major
    cv::Mat small_, hsv_;
};

// The same descriptor by counting pixels directly (for the tests).
void reference_colour(const cv::Mat &bgr, float x, float y, float w, float h, const ColourParams &p, float *out);

} // namespace gtk

#endif
