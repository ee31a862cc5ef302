// Camera-motion compensation for gentrack-demo: the motion of a moving camera
// from one frame to the next, read from a file (gentrack-sim's cmc.txt and
// cmc_affine.txt) or estimated from the images (sparse optical flow on the
// background, BoT-SORT's approach), in the library's convention
// (gentrack_camera_motion): previous frame's pixels to the current frame's,
// det.txt coordinates (the centre of pixel column i is at x = i + 0.5).
#ifndef GENTRACK_TOOLS_CMC_HPP
#define GENTRACK_TOOLS_CMC_HPP

#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "gentrack/gentrack.h"
#include "mot_io.hpp" // PartialFile

namespace gtk {

// A motion as a 3x3 matrix in double precision (composition keeps the
// precision; the library gets floats).
struct Motion {
    bool none = true;        // no motion given (the library gets GENTRACK_CAMERA_NONE)
    bool projective = false; // a homography (else an affine: last row 0 0 1)
    double m[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
};

// first, then second: the motion from frame a to c given a -> b and b -> c.
Motion compose(const Motion &first, const Motion &second);

// The library's struct for m.
gentrack_camera_motion to_camera(const Motion &m);

// Whether the library accepts m for an image centred at (cx, cy): the same
// float test as gentrack_step_frame's (finite, |value| <= 1e12, a homography
// keeps the centre on its side of the horizon, the linear part there has a
// determinant above 1e-6: not singular, not mirrored). det gets that
// determinant (0 when the centre is past the horizon).
bool motion_valid(const Motion &m, float cx, float cy, double *det = nullptr);

// A file of per-frame motions, the format of gentrack-sim's cmc.txt
// (frame,h11,...,h33) and cmc_affine.txt (frame,a11,...,a23):
//
//  - one line per frame: the frame number, then 9 values (a homography,
//    row-major) or 6 (an affine), comma-separated, blanks around them
//    allowed; numbers in C syntax, exponents allowed, '.' as decimal point
//    whatever the locale; both kinds may be mixed;
//  - blank lines and lines starting with '#' are ignored;
//  - frames strictly increasing; a frame without a line has no motion (the
//    identity); lines for frames after seq_length (when > 0) are not used
//    (one warning); an empty file is one warning;
//  - a homography is taken up to scale (one with a negative scale at the
//    image centre is negated).
//
// Errors (ToolError, "path:line: ..."): a wrong number of fields, a field
// that is not a number, a frame that is not an integer >= 1, a value that is
// not finite, a frame not after the previous line's, a matrix the library
// would refuse at the image centre (cx, cy) (motion_valid). A missing or
// unreadable file is "path: ...".
struct CmcFile {
    struct Row {
        int frame;
        int line;
        Motion motion;
    };
    std::string path;
    std::vector<Row> rows;             // increasing frames
    std::vector<std::string> warnings;
    bool moves = false;                // some row is not the identity
    // The motion from frame `from` to frame `to` (from < to): the rows of
    // frames from+1 .. to composed; none when there is no such row. *line
    // gets the line of the last of them (0 when none).
    Motion between(int from, int to, int *line = nullptr) const;
};
CmcFile read_cmc_file(const std::string &path, float cx, float cy, int seq_length);

// The motion between consecutive frames estimated from the images: corners
// (cv::goodFeaturesToTrack) on the previous frame's grey image away from the
// detections of both frames, followed into this frame by pyramidal
// Lucas-Kanade optical flow, kept when the flow back lands within a pixel of
// where they started, then a RANSAC fit: a similarity (rotation, uniform
// scale, translation; cv::estimateAffinePartial2D, as BoT-SORT), an affine
// (cv::estimateAffine2D) or a homography (cv::findHomography). Frames wider than
// max_width are scaled down first (the motion scaled back). When the
// estimate fails (too few corners or flows, too few RANSAC inliers, or a
// motion no camera makes between two frames) the step gets no motion and
// the frame is counted as a fallback. When the median flow is below
// still_px the camera stood still (the flow's own noise is about 0.05 px):
// the step gets no motion either, so an estimate's noise cannot perturb a
// still camera's tracking (a homography fitted to a still camera's flows
// moves the image corners by 0.3 px, at 1080p, in half the frames).
class CmcEstimator {
public:
    enum class Model { Similarity, Affine, Homography };
    static const char *model_name(Model m);
    enum Outcome { kFirst, kOk, kStill, kFewCorners, kFewFlows, kNoFit, kImplausible, kOutcomes };

    CmcEstimator(Model model, int max_width) : model_(model), max_width_(max_width) {}
    // The motion from the previous call's frame to this one (a BGR image);
    // dets are this frame's detections (in det.txt coordinates).
    Motion estimate(const cv::Mat &bgr, const std::vector<gentrack_detection> &dets);

    Outcome last_outcome() const { return last_; }
    int inliers() const { return inliers_; }     // of the last estimate
    uint64_t count(Outcome o) const { return counts_[o]; }
    uint64_t fallbacks() const; // frames after the first without an estimate
    const std::vector<double> &ms() const { return ms_; } // per call
    int work_width() const { return work_w_; }
    int work_height() const { return work_h_; }
    static const char *outcome_name(Outcome o);

    // tuning, documented in docs/tools.md
    struct Params {
        int max_corners = 300;
        double quality = 0.01;
        double min_distance = 6.0;   // px of the working image
        int win = 15, levels = 3, iterations = 10; // Lucas-Kanade window, pyramid levels above the image, steps
        int min_points = 20;         // corners and flows needed
        int min_inliers = 12;
        double flow_back = 1.0;      // forward-backward error, px
        double ransac = 1.5;         // RANSAC threshold, px
        double mask_margin = 0.1;    // boxes grown by this share of their size ...
        double mask_pixels = 4.0;    // ... plus this many px each side
        double scale_min = 0.67, scale_max = 1.5; // sqrt(det) of the linear part at the centre
        double still_px = 0.2;       // median flow in full-size px below which the camera is still
    };
    Params params;

private:
    Model model_;
    int max_width_;
    int work_w_ = 0, work_h_ = 0;
    cv::Mat prev_, work_, grey_, mask_;       // grey working images: the previous frame's, this one's
    std::vector<cv::Mat> prev_pyr_, pyr_;     // their pyramids (with derivatives) for the flow
    std::vector<gentrack_detection> prev_dets_;
    Outcome last_ = kFirst;
    int inliers_ = 0;
    uint64_t counts_[kOutcomes] = {};
    std::vector<double> ms_;
};

// Writes motions in read_cmc_file's format (path + ".partial", renamed by
// commit(), deleted when never committed): shortest round-trip decimals, so
// reading the file back gives the same doubles.
class CmcWriter {
public:
    explicit CmcWriter(const std::string &path);
    CmcWriter(const CmcWriter &) = delete;
    CmcWriter &operator=(const CmcWriter &) = delete;
    void write(int frame, const Motion &m);
    void comment(const std::string &text);
    void commit();

private:
    PartialFile file_;
};

} // namespace gtk

#endif
