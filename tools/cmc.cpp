// Camera-motion compensation for gentrack-demo: motion files and the
// optical-flow estimator (see cmc.hpp).
#include "cmc.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string_view>
#include <system_error>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "mot_io.hpp"
#include "text.hpp"

namespace gtk {
namespace {

namespace fs = std::filesystem;

std::string where(const std::string &path, int line)
{
    return path + ":" + std::to_string(line) + ": ";
}

// r = a * b (3x3, row-major)
void mul3(const double *a, const double *b, double *r)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
}

bool is_identity(const Motion &m)
{
    static const double id[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
    for (int i = 0; i < (m.projective ? 9 : 6); i++)
        if (m.m[i] != id[i])
            return false;
    return true;
}

const char *const kHomographyNames[9] = {"h11", "h12", "h13", "h21", "h22", "h23", "h31", "h32", "h33"};
const char *const kAffineNames[6] = {"a11", "a12", "a13", "a21", "a22", "a23"};

} // namespace

Motion compose(const Motion &first, const Motion &second)
{
    if (first.none)
        return second;
    if (second.none)
        return first;
    Motion r;
    r.none = false;
    r.projective = first.projective || second.projective;
    mul3(second.m, first.m, r.m);
    if (r.projective && r.m[8] > 0.0 && std::isfinite(r.m[8])) { // keep the scale near 1 over long products
        const double s = r.m[8];
        for (double &v : r.m)
            v /= s;
    } else if (!r.projective) {
        r.m[6] = r.m[7] = 0.0;
        r.m[8] = 1.0;
    }
    return r;
}

gentrack_camera_motion to_camera(const Motion &m)
{
    gentrack_camera_motion c{};
    c.kind = m.none ? GENTRACK_CAMERA_NONE : m.projective ? GENTRACK_CAMERA_HOMOGRAPHY : GENTRACK_CAMERA_AFFINE;
    if (!m.none)
        for (int i = 0; i < (m.projective ? 9 : 6); i++) {
            const double v = m.m[i];
            // beyond float's range: infinite, which motion_valid refuses
            c.m[i] = std::fabs(v) > (double)std::numeric_limits<float>::max() ? (v > 0 ? INFINITY : -INFINITY)
                                                                               : (float)v;
        }
    return c;
}

bool motion_valid(const Motion &motion, float cx, float cy, double *det)
{
    if (det)
        *det = 0.0;
    if (motion.none)
        return true;
    // the library's test (src/camera.c), in float as it computes it
    const gentrack_camera_motion c = to_camera(motion);
    const int n = motion.projective ? 9 : 6;
    for (int i = 0; i < n; i++)
        if (!std::isfinite(c.m[i]) || std::fabs(c.m[i]) > 1e12f)
            return false;
    const float *m = c.m;
    float j[4];
    if (!motion.projective) {
        j[0] = m[0];
        j[1] = m[1];
        j[2] = m[3];
        j[3] = m[4];
    } else {
        const float w = m[6] * cx + m[7] * cy + m[8];
        if (!(w > 0.0f))
            return false;
        const float px = (m[0] * cx + m[1] * cy + m[2]) / w, py = (m[3] * cx + m[4] * cy + m[5]) / w;
        j[0] = (m[0] - px * m[6]) / w;
        j[1] = (m[1] - px * m[7]) / w;
        j[2] = (m[3] - py * m[6]) / w;
        j[3] = (m[4] - py * m[7]) / w;
        if (!std::isfinite(px) || !std::isfinite(py))
            return false;
    }
    for (float v : j)
        if (!std::isfinite(v))
            return false;
    const float d = j[0] * j[3] - j[1] * j[2];
    if (det)
        *det = d;
    return d > 1e-6f;
}

// ---- files --------------------------------------------------------------------

Motion CmcFile::between(int from, int to, int *line) const
{
    Motion r;
    if (line)
        *line = 0;
    auto it = std::upper_bound(rows.begin(), rows.end(), from, [](int f, const Row &row) { return f < row.frame; });
    for (; it != rows.end() && it->frame <= to; ++it) {
        r = compose(r, it->motion);
        if (line)
            *line = it->line;
    }
    return r;
}

CmcFile read_cmc_file(const std::string &path, float cx, float cy, int seq_length)
{
    const std::vector<std::string> lines = read_text_lines(path);
    CmcFile out;
    out.path = path;
    int prev_frame = 0, prev_line = 0, beyond = 0, beyond_line = 0, comments = 0;
    for (std::size_t li = 0; li < lines.size(); li++) {
        const int line = static_cast<int>(li + 1);
        const std::string_view text = trim(lines[li]);
        if (text.empty() || text[0] == '#') {
            comments += !text.empty();
            continue;
        }
        std::string_view fields[10];
        std::size_t n = 0, start = 0;
        for (;;) {
            const std::size_t comma = text.find(',', start);
            if (n < 10)
                fields[n] = trim(text.substr(start, comma == std::string_view::npos ? comma : comma - start));
            n++;
            if (comma == std::string_view::npos)
                break;
            start = comma + 1;
        }
        if (n != 10 && n != 7)
            throw ToolError(where(path, line) + "expected the frame and 9 values (a homography, " +
                            "frame,h11,...,h33) or 6 (an affine, frame,a11,...,a23), found " + std::to_string(n) +
                            " fields");
        const bool projective = n == 10;
        const char *const *names = projective ? kHomographyNames : kAffineNames;
        long long frame = 0;
        double f0 = 0.0;
        if (!parse_number(fields[0], f0))
            throw ToolError(where(path, line) + "field 1 (frame) is not a number: " + quote(fields[0]));
        if (!parse_integer(fields[0], frame))
            throw ToolError(where(path, line) + "frame " + quote(fields[0]) + " is not an integer");
        if (frame < 1)
            throw ToolError(where(path, line) + "frame " + std::to_string(frame) +
                            " is before the first frame (frames start at 1)");
        if (frame > std::numeric_limits<int>::max())
            throw ToolError(where(path, line) + "frame " + std::to_string(frame) + " is too large");
        if (frame <= prev_frame)
            throw ToolError(where(path, line) + "frame " + std::to_string(frame) + " after frame " +
                            std::to_string(prev_frame) + " (line " + std::to_string(prev_line) +
                            "): frames must increase, one line per frame");
        prev_frame = (int)frame;
        prev_line = line;
        Motion m;
        m.none = false;
        m.projective = projective;
        double *dst = m.m;
        for (std::size_t i = 1; i < n; i++) {
            double v = 0.0;
            if (!parse_number(fields[i], v))
                throw ToolError(where(path, line) + "field " + std::to_string(i + 1) + " (" + names[i - 1] +
                                ") is not a number: " + quote(fields[i]));
            if (!std::isfinite(v))
                throw ToolError(where(path, line) + names[i - 1] + " = " + quote(fields[i]) + " is not finite");
            dst[i - 1] = v;
        }
        if (projective) {
            // a homography is defined up to scale: a negative one is the same map
            const double w = m.m[6] * cx + m.m[7] * cy + m.m[8];
            if (w < 0.0)
                for (double &v : m.m)
                    v = -v;
        }
        double det = 0.0;
        if (!motion_valid(m, cx, cy, &det)) {
            char buf[48];
            std::snprintf(buf, sizeof buf, "%.3g", det);
            throw ToolError(where(path, line) + "frame " + std::to_string(frame) + ": the " +
                            (projective ? "homography" : "affine") + " is not a camera motion gentrack accepts (" +
                            (projective ? "it sends the image centre past the horizon, or " : "") +
                            "its linear part at the image centre is singular or mirrors the image: determinant " +
                            buf + ", or a value beyond 1e12)");
        }
        if (seq_length > 0 && frame > seq_length) {
            if (beyond++ == 0)
                beyond_line = line;
            continue;
        }
        out.moves = out.moves || !is_identity(m);
        out.rows.push_back(CmcFile::Row{(int)frame, line, m});
    }
    if (beyond)
        out.warnings.push_back(path + ": " + std::to_string(beyond) + (beyond == 1 ? " line" : " lines") +
                               " for frames after seqLength " + std::to_string(seq_length) + " (first at line " +
                               std::to_string(beyond_line) + "): not used");
    // (a file of comments alone is --save-cmc's for a still camera)
    if (out.rows.empty() && !beyond && !comments)
        out.warnings.push_back(path + ": empty: every frame taken as still");
    return out;
}

// ---- estimation ---------------------------------------------------------------

const char *CmcEstimator::outcome_name(Outcome o)
{
    switch (o) {
    case kFirst: return "first frame";
    case kOk: return "estimated";
    case kStill: return "still";
    case kFewCorners: return "too few corners";
    case kFewFlows: return "too few flows";
    case kNoFit: return "no RANSAC fit";
    case kImplausible: return "implausible motion";
    default: return "?";
    }
}

const char *CmcEstimator::model_name(Model m)
{
    return m == Model::Similarity ? "similarity" : m == Model::Affine ? "affine" : "homography";
}

uint64_t CmcEstimator::fallbacks() const
{
    return counts_[kFewCorners] + counts_[kFewFlows] + counts_[kNoFit] + counts_[kImplausible];
}

Motion CmcEstimator::estimate(const cv::Mat &bgr, const std::vector<gentrack_detection> &dets)
{
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    // work_ and pyr_ still hold the frame before the previous one: their
    // buffers are reused (no page faults for fresh allocations every frame)
    cv::Mat &work = work_;
    const int full_w = bgr.cols, full_h = bgr.rows;
    if (max_width_ > 0 && full_w > max_width_) {
        const int h = std::max(1, (int)std::lround((double)full_h * max_width_ / full_w));
        cv::cvtColor(bgr, grey_, cv::COLOR_BGR2GRAY);
        cv::resize(grey_, work, cv::Size(max_width_, h), 0, 0, cv::INTER_AREA);
    } else {
        cv::cvtColor(bgr, work, cv::COLOR_BGR2GRAY);
    }
    const cv::Size win(params.win, params.win);
    cv::buildOpticalFlowPyramid(work, pyr_, win, params.levels, true);
    // the working image's pixel centres sit at the full image's scaled ones:
    // in det.txt coordinates (centres at +0.5) the resize is a pure scaling
    const double sx = (double)work.cols / full_w, sy = (double)work.rows / full_h;
    work_w_ = work.cols;
    work_h_ = work.rows;

    Motion out;
    Outcome outcome = kFirst;
    inliers_ = 0;
    if (!prev_.empty() && prev_.size() == work.size()) {
        // the background: everything but the people of both frames, a little wider
        cv::Mat &mask = mask_;
        mask.create(work.size(), CV_8U);
        mask.setTo(255);
        auto cut = [&](const gentrack_detection &d) {
            const double mx = params.mask_margin * d.w + params.mask_pixels, my = params.mask_margin * d.h + params.mask_pixels;
            const int x0 = std::max(0, (int)std::floor((d.x - mx) * sx)),
                      y0 = std::max(0, (int)std::floor((d.y - my) * sy));
            const int x1 = std::min(work.cols, (int)std::ceil((d.x + d.w + mx) * sx)),
                      y1 = std::min(work.rows, (int)std::ceil((d.y + d.h + my) * sy));
            if (x1 > x0 && y1 > y0)
                mask(cv::Rect(x0, y0, x1 - x0, y1 - y0)).setTo(0);
        };
        for (const auto &d : prev_dets_)
            cut(d);
        for (const auto &d : dets)
            cut(d);
        std::vector<cv::Point2f> p0, p1, back;
        cv::goodFeaturesToTrack(prev_, p0, params.max_corners, params.quality, params.min_distance, mask, 3);
        if ((int)p0.size() < params.min_points) {
            outcome = kFewCorners;
        } else {
            std::vector<uchar> ok, ok_back;
            std::vector<float> err;
            const cv::TermCriteria stop(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, params.iterations, 0.01);
            cv::calcOpticalFlowPyrLK(prev_pyr_, pyr_, p0, p1, ok, err, win, params.levels, stop);
            cv::calcOpticalFlowPyrLK(pyr_, prev_pyr_, p1, back, ok_back, err, win, params.levels, stop);
            std::vector<cv::Point2f> a, b;
            for (size_t i = 0; i < p0.size(); i++)
                if (ok[i] && ok_back[i] && std::hypot(back[i].x - p0[i].x, back[i].y - p0[i].y) < params.flow_back) {
                    a.push_back(p0[i]);
                    b.push_back(p1[i]);
                }
            // the median flow, in full-size px: below still_px the camera stood still
            std::vector<double> flow(a.size());
            for (size_t i = 0; i < a.size(); i++)
                flow[i] = std::hypot((b[i].x - a[i].x) / sx, (b[i].y - a[i].y) / sy);
            std::nth_element(flow.begin(), flow.begin() + flow.size() / 2, flow.end());
            if ((int)a.size() < params.min_points) {
                outcome = kFewFlows;
            } else if (flow[flow.size() / 2] < params.still_px) {
                outcome = kStill;
            } else {
                std::vector<uchar> inl;
                cv::Mat h;
                if (model_ != Model::Homography) {
                    const cv::Mat aff =
                        model_ == Model::Similarity
                            ? cv::estimateAffinePartial2D(a, b, inl, cv::RANSAC, params.ransac, 2000, 0.99, 10)
                            : cv::estimateAffine2D(a, b, inl, cv::RANSAC, params.ransac, 2000, 0.99, 10);
                    if (!aff.empty()) {
                        h = cv::Mat::eye(3, 3, CV_64F);
                        aff.convertTo(h.rowRange(0, 2), CV_64F);
                    }
                } else {
                    h = cv::findHomography(a, b, cv::RANSAC, params.ransac, inl, 2000, 0.995);
                    if (!h.empty())
                        h.convertTo(h, CV_64F);
                }
                inliers_ = (int)std::count(inl.begin(), inl.end(), (uchar)1);
                if (h.empty() || inliers_ < params.min_inliers) {
                    outcome = kNoFit;
                } else {
                    // OpenCV's coordinates put pixel centres at integers: in
                    // det.txt coordinates of the working image H = T Hcv T^-1
                    // (T the shift by +0.5), then D^-1 H D for the full image
                    // (D the scaling by sx, sy)
                    const cv::Mat t = (cv::Mat_<double>(3, 3) << 1, 0, 0.5, 0, 1, 0.5, 0, 0, 1);
                    const cv::Mat ti = (cv::Mat_<double>(3, 3) << 1, 0, -0.5, 0, 1, -0.5, 0, 0, 1);
                    const cv::Mat d = (cv::Mat_<double>(3, 3) << sx, 0, 0, 0, sy, 0, 0, 0, 1);
                    const cv::Mat di = (cv::Mat_<double>(3, 3) << 1 / sx, 0, 0, 0, 1 / sy, 0, 0, 0, 1);
                    cv::Mat full = di * t * h * ti * d;
                    if (model_ == Model::Homography && full.at<double>(2, 2) != 0.0)
                        full /= full.at<double>(2, 2);
                    out.none = false;
                    out.projective = model_ == Model::Homography;
                    for (int i = 0; i < 9; i++)
                        out.m[i] = full.at<double>(i / 3, i % 3);
                    if (!out.projective) {
                        out.m[6] = out.m[7] = 0.0;
                        out.m[8] = 1.0;
                    }
                    double det = 0.0;
                    const bool valid = motion_valid(out, 0.5f * (float)full_w, 0.5f * (float)full_h, &det);
                    const double scale = std::sqrt(std::max(det, 0.0));
                    if (!valid || scale < params.scale_min || scale > params.scale_max) {
                        out = Motion();
                        outcome = kImplausible;
                    } else {
                        outcome = kOk;
                    }
                }
            }
        }
    }
    std::swap(prev_, work_);
    std::swap(prev_pyr_, pyr_);
    prev_dets_ = dets;
    last_ = outcome;
    counts_[outcome]++;
    ms_.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    return out;
}

// ---- writer -------------------------------------------------------------------

CmcWriter::CmcWriter(const std::string &path) : file_(path) {}

void CmcWriter::write(int frame, const Motion &m)
{
    std::string line = std::to_string(frame);
    for (int i = 0; i < (m.projective ? 9 : 6); i++) {
        char buf[40];
        const auto r = std::to_chars(buf, buf + sizeof buf, m.m[i]); // shortest round trip
        line += ',';
        line.append(buf, (size_t)(r.ptr - buf));
    }
    file_.put(line + "\n");
}

void CmcWriter::comment(const std::string &text)
{
    file_.put("# " + text + "\n");
}

void CmcWriter::commit()
{
    file_.commit();
}

} // namespace gtk
