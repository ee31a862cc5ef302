// gentrack-demo: runs the tracker on a MOTChallenge sequence folder or a video
// file and writes MOTChallenge results, optionally an annotated video. All file
// I/O, OpenCV, HoG, the people detector and the camera-motion estimate live
// here; the library only sees detections, descriptors and camera motions.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>
#include <opencv2/videoio.hpp>
#include <opencv2/videoio/registry.hpp>

#include "cmc.hpp"
#include "colour.hpp"
#include "config_file.hpp"
#include "gentrack/gentrack.h"
#include "hog.hpp"
#include "mot_io.hpp"

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

const char *kUsage =
    "usage: gentrack-demo (--seq DIR | --input VIDEO) --out FILE [options]\n"
    "\n"
    "Tracks a MOTChallenge sequence folder (seqinfo.ini, det/det.txt, optional img1/)\n"
    "or a video file and writes MOTChallenge results: frame,id,x,y,w,h,conf,-1,-1,-1\n"
    "(confirmed tracks; frames numbered from 1).\n"
    "\n"
    "  --seq DIR        sequence folder\n"
    "  --input VIDEO    a video file instead (anything OpenCV's VideoCapture reads);\n"
    "                   frame rate and size from the video; needs --det or --detector\n"
    "  --out FILE       results file (written as FILE.partial, renamed when complete)\n"
    "  --det FILE       detections, MOTChallenge det.txt (with --seq: instead of\n"
    "                   DIR/det/det.txt; with --input: frame 1 is the video's first)\n"
    "  --detector hog   detect people in every frame (OpenCV's HOG people detector)\n"
    "                   instead of reading detections (with --seq: in img1/)\n"
    "  --detector-width W  frames wider than W pixels are scaled down to W for the\n"
    "                   detector, boxes scaled back (default 1920; 0: never)\n"
    "  --save-det FILE  also write the detector's detections as det.txt (for --det)\n"
    "  --video FILE     annotated video (.mp4 or .avi); blank canvas without img1/\n"
    "  --assoc MODE     association: auto (default), clustered, region, global\n"
    "  --seed N         PRNG seed (default: the library's)\n"
    "  --config FILE    library parameters, key = value (see --print-config)\n"
    "  --frames A:B     only frames A..B (1-based, inclusive; A: or :B allowed)\n"
    "  --no-appearance  ignore the images and track on motion alone\n"
    "  --appearance KIND  descriptor per box from the images (img1/ or the video):\n"
    "                   hog-colour (default): HoG (shape) and colour histograms (clothes),\n"
    "                     both from per-frame integral images, 128 floats;\n"
    "                   hog: HoG alone, the paper's descriptor, 72 floats;\n"
    "                   hog-opencv: cv::HOGDescriptor per box (the slow classic, to compare)\n"
    "  --hog KIND       0.1's flag: integral = --appearance hog, opencv = hog-opencv\n"
    "  --cmc-file FILE  camera motion per frame, previous frame to this one (ego-motion\n"
    "                   compensation): lines frame,h11,...,h33 (a homography) or\n"
    "                   frame,a11,...,a23 (an affine), gentrack-sim's cmc.txt and\n"
    "                   cmc_affine.txt; a frame without a line is still\n"
    "  --cmc            estimate the camera motion from the images (img1/ or the video):\n"
    "                   optical flow on the background, a RANSAC fit; a frame where\n"
    "                   it fails is taken as still (counted in the summary)\n"
    "  --cmc-model M    what --cmc fits: homography (default), affine, or similarity\n"
    "                   (rotation, uniform scale and translation: BoT-SORT's)\n"
    "  --cmc-width W    frames wider than W are scaled down to W for --cmc (default 960;\n"
    "                   0: never)\n"
    "  --save-cmc FILE  also write --cmc's estimates as a --cmc-file\n"
    "  --save-camera FILE  write the camera motion each step applied (the library's\n"
    "                   estimate from the boxes, camera_estimate, or the one given) as a\n"
    "                   --cmc-file, with a comment per step: where it came from, how many\n"
    "                   track-detection pairs supported it\n"
    "  --show           show the annotated frames in a window\n"
    "  --print-config   print the effective configuration and exit\n"
    "  --quiet          no progress bar or summary\n"
    "  --help           this text\n";

struct Options {
    std::string seq, input, out, det, video, config;
    std::string detector, save_det; // detector: "" (read detections) or "hog"
    int detector_width = 1920;      // 0: detect at full size
    bool have_assoc = false;
    uint32_t assoc_mode = GENTRACK_ASSOC_AUTO;
    bool have_seed = false;
    uint64_t seed = 0;
    int first = 1, last = 0;  // last 0 = to the end (frame numbers fit an int: --frames checks)
    bool show = false, print_config = false, quiet = false, no_appearance = false;
    std::string appearance = "hog-colour";
    std::string cmc_file, save_cmc; // --cmc-file, --save-cmc
    std::string save_camera;        // --save-camera
    bool cmc = false;               // --cmc: estimate from the images
    bool have_cmc_model = false, have_cmc_width = false;
    gtk::CmcEstimator::Model cmc_model = gtk::CmcEstimator::Model::Homography;
    int cmc_width = 960;            // 0: estimate at full size
};

// A fatal error. Thrown, never std::exit(): unwinding runs the destructors,
// so a ResultsWriter removes its .partial file whatever stopped the run.
struct Fatal : std::runtime_error {
    int code;
    Fatal(const std::string &msg, int c) : std::runtime_error(msg), code(c) {}
};

// Bad command line: exit status 2.
[[noreturn]] void die(const std::string &msg) { throw Fatal(msg, 2); }
// A failure while running (input, library, output): exit status 1.
[[noreturn]] void fail(const std::string &msg) { throw Fatal(msg, 1); }

uint64_t parse_u64(const std::string &flag, const std::string &v, uint64_t max = UINT64_MAX)
{
    char *end = nullptr;
    errno = 0;
    unsigned long long x = std::strtoull(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || errno != 0 || v[0] == '-')
        die(flag + " needs a non-negative integer, got '" + v + "'");
    if (x > max)
        die(flag + ": " + v + " is larger than " + std::to_string(max));
    return x;
}

void parse_frames(const std::string &v, Options &o)
{
    const auto colon = v.find(':');
    if (colon == std::string::npos)
        die("--frames needs A:B, got '" + v + "'");
    const std::string a = v.substr(0, colon), b = v.substr(colon + 1);
    // frame numbers are 1..INT_MAX (seqLength's range): anything larger is an
    // error, never a silent wrap (4294967297 must not become 1)
    o.first = a.empty() ? 1 : (int)parse_u64("--frames", a, INT_MAX);
    o.last = b.empty() ? 0 : (int)parse_u64("--frames", b, INT_MAX);
    if (o.first < 1 || (o.last != 0 && o.last < o.first))
        die("--frames A:B needs 1 <= A <= B, got '" + v + "'");
}

Options parse_args(int argc, char **argv)
{
    Options o;
    for (int i = 1; i < argc; i++) {
        const std::string a = argv[i];
        auto value = [&](void) -> std::string {
            if (i + 1 >= argc)
                die(a + " needs a value");
            return argv[++i];
        };
        if (a == "--help" || a == "-h") {
            std::cout << kUsage;
            std::exit(0);
        } else if (a == "--seq") o.seq = value();
        else if (a == "--input") o.input = value();
        else if (a == "--out") o.out = value();
        else if (a == "--det") o.det = value();
        else if (a == "--detector") {
            o.detector = value();
            if (o.detector != "hog")
                die("--detector: unknown detector '" + o.detector + "'; available: hog");
        }
        else if (a == "--detector-width") {
            o.detector_width = (int)parse_u64(a, value(), GENTRACK_IMAGE_LIMIT);
            if (o.detector_width > 0 && o.detector_width < 64)
                die("--detector-width must be 0 or at least 64 (the detector's window is 64x128)");
        }
        else if (a == "--save-det") o.save_det = value();
        else if (a == "--video") o.video = value();
        else if (a == "--assoc") {
            const std::string m = value();
            try {
                o.assoc_mode = gtk::parse_assoc_mode(m);
            } catch (const gtk::ToolError &e) {
                die(e.what());
            }
            o.have_assoc = true;
        }
        else if (a == "--config") o.config = value();
        else if (a == "--seed") { o.seed = parse_u64(a, value()); o.have_seed = true; }
        else if (a == "--frames") parse_frames(value(), o);
        else if (a == "--cmc-file") o.cmc_file = value();
        else if (a == "--cmc") o.cmc = true;
        else if (a == "--cmc-model") {
            const std::string m = value();
            if (m == "similarity")
                o.cmc_model = gtk::CmcEstimator::Model::Similarity;
            else if (m == "affine")
                o.cmc_model = gtk::CmcEstimator::Model::Affine;
            else if (m == "homography")
                o.cmc_model = gtk::CmcEstimator::Model::Homography;
            else
                die("--cmc-model: unknown model '" + m + "'; available: similarity, affine, homography");
            o.have_cmc_model = true;
        }
        else if (a == "--cmc-width") {
            o.cmc_width = (int)parse_u64(a, value(), GENTRACK_IMAGE_LIMIT);
            if (o.cmc_width > 0 && o.cmc_width < 64)
                die("--cmc-width must be 0 or at least 64");
            o.have_cmc_width = true;
        }
        else if (a == "--save-cmc") o.save_cmc = value();
        else if (a == "--save-camera") o.save_camera = value();
        else if (a == "--show") o.show = true;
        else if (a == "--print-config") o.print_config = true;
        else if (a == "--quiet") o.quiet = true;
        else if (a == "--no-appearance") o.no_appearance = true;
        else if (a == "--appearance") {
            o.appearance = value();
            if (o.appearance != "hog-colour" && o.appearance != "hog" && o.appearance != "hog-opencv")
                die("--appearance: unknown kind '" + o.appearance + "'; available: hog-colour, hog, hog-opencv");
        }
        else if (a == "--hog") {
            const std::string k = value();
            if (k != "integral" && k != "opencv")
                die("--hog: unknown kind '" + k + "'; available: integral, opencv");
            o.appearance = k == "opencv" ? "hog-opencv" : "hog";
        }
        else die("unknown option '" + a + "' (see --help)");
    }
    if (!o.seq.empty() && !o.input.empty())
        die("--seq and --input exclude each other: track a sequence folder or a video file");
    if (o.seq.empty() && o.input.empty())
        die("--seq DIR or --input VIDEO is required (see --help)");
    if (!o.det.empty() && !o.detector.empty())
        die("--det and --detector exclude each other: read detections from a file or detect them");
    if (!o.input.empty() && o.det.empty() && o.detector.empty())
        die("--input " + o.input + " needs detections: --det FILE (MOTChallenge det.txt) or --detector hog");
    if (!o.save_det.empty() && o.detector.empty())
        die("--save-det needs --detector (it writes the detector's detections)");
    if (!o.save_det.empty() && !o.out.empty() && fs::path(o.save_det) == fs::path(o.out))
        die("--save-det and --out name the same file '" + o.out + "'");
    if (o.cmc && !o.cmc_file.empty())
        die("--cmc and --cmc-file exclude each other: estimate the camera motion or read it from a file");
    if ((o.have_cmc_model || o.have_cmc_width || !o.save_cmc.empty()) && !o.cmc)
        die(std::string(o.have_cmc_model ? "--cmc-model" : o.have_cmc_width ? "--cmc-width" : "--save-cmc") +
            " needs --cmc (it is about the estimate from the images)");
    for (const std::string *other : {&o.out, &o.video, &o.save_det, &o.save_camera})
        if (!o.save_cmc.empty() && !other->empty() && fs::path(o.save_cmc) == fs::path(*other))
            die("--save-cmc and another output name the same file '" + o.save_cmc + "'");
    for (const std::string *other : {&o.out, &o.video, &o.save_det, &o.cmc_file})
        if (!o.save_camera.empty() && !other->empty() && fs::path(o.save_camera) == fs::path(*other))
            die("--save-camera and another file name the same file '" + o.save_camera + "'");
    if (o.out.empty() && !o.print_config)
        die("--out FILE is required (see --help)");
    return o;
}

// Appearance for the library's callback: HoG and colour histograms from
// integral images built once per frame, or cv::HOGDescriptor per box.
struct Appearance {
    gtk::IntegralHog hog;
    gtk::IntegralColour colour;
    bool opencv = false;    // cv::HOGDescriptor per box instead
    bool with_colour = true;
    cv::Mat frame;          // the current frame, for the opencv path
    double seconds = 0.0;
    uint64_t boxes = 0;
    uint32_t out_len = 0;   // descriptor_len the tracker was configured with
    // HoG and colour parts are unit vectors each; weighted so the whole is
    // one too, the cosine is 0.49 x HoG's + 0.51 x colour's
    static constexpr float kHogWeight = 0.7f;
    int length() const
    {
        return opencv ? gtk::cv_hog_length() : hog.length() + (with_colour ? colour.length() : 0);
    }
    void set_frame(const cv::Mat &img)
    {
        if (opencv) {
            frame = img;
            return;
        }
        hog.set_frame(img);
        if (with_colour)
            colour.set_frame(img);
    }
    void describe(const gentrack_rect &b, float *out) const
    {
        if (opencv) {
            gtk::cv_hog_describe(frame, b.x, b.y, b.w, b.h, out);
            return;
        }
        hog.describe(b.x, b.y, b.w, b.h, out);
        if (!with_colour)
            return;
        const int hl = hog.length(), cl = colour.length();
        const float wc = std::sqrt(1.0f - kHogWeight * kHogWeight);
        colour.describe(b.x, b.y, b.w, b.h, out + hl);
        for (int k = 0; k < hl; k++)
            out[k] *= kHogWeight;
        for (int k = 0; k < cl; k++)
            out[hl + k] *= wc;
    }
};

int describe_cb(void *user, const gentrack_rect *boxes, uint32_t n, float *out)
{
    auto *a = static_cast<Appearance *>(user);
    // the tracker sized out for n * descriptor_len floats: a descriptor of
    // another length must never be written there (run() refuses such a
    // configuration; this is the second line of defence)
    if ((uint32_t)a->length() != a->out_len)
        return -1;
    const auto t0 = Clock::now();
    const size_t len = (size_t)a->length();
    for (uint32_t i = 0; i < n; i++)
        a->describe(boxes[i], out + (size_t)i * len);
    a->seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    a->boxes += n;
    return 0;
}

// OpenCV's HOG people detector (Dalal and Triggs: HOG features, the linear
// SVM of cv::HOGDescriptor::getDefaultPeopleDetector(), a 64x128 window) for
// inputs that come without detections.
struct PeopleDetector {
    // detectMultiScale: SVM margin threshold, window stride, padding, scale step
    // and the number of overlapping windows grouped into one detection
    static constexpr double kHitThreshold = 0.0, kScale = 1.05, kGroupThreshold = 2.0;
    static constexpr int kStride = 8, kPadding = 16;
    cv::HOGDescriptor hog;
    int max_width;            // frames wider than this are scaled down first (0: never)
    double seconds = 0.0;
    uint64_t found = 0;
    double weight_min = INFINITY, weight_max = -INFINITY;
    explicit PeopleDetector(int width) : max_width(width)
    {
        hog.setSVMDetector(cv::HOGDescriptor::getDefaultPeopleDetector());
    }
    // The grouped detection's weight (the SVM margin of its best window, about
    // 0 to 4; 0 is the SVM's decision boundary) as a confidence in (0, 1):
    // a logistic 1 / (1 + exp(-3 (w - 0.5))). Weight 0.5 gives 0.5, weight 1
    // gives 0.82 (above the default birth_confidence 0.8, so clear detections
    // start tracks and weaker ones only continue them), 2 gives 0.99.
    static float confidence(double weight) { return (float)(1.0 / (1.0 + std::exp(-3.0 * (weight - 0.5)))); }
    void detect(const cv::Mat &img, std::vector<gentrack_detection> &out)
    {
        const auto t0 = Clock::now();
        out.clear();
        cv::Mat small = img;
        double scale = 1.0;
        if (max_width > 0 && img.cols > max_width) {
            scale = (double)max_width / img.cols;
            cv::resize(img, small, cv::Size(), scale, scale, cv::INTER_AREA);
        }
        std::vector<cv::Rect> rects;
        std::vector<double> weights;
        hog.detectMultiScale(small, rects, weights, kHitThreshold, cv::Size(kStride, kStride),
                             cv::Size(kPadding, kPadding), kScale, kGroupThreshold, false);
        for (size_t i = 0; i < rects.size(); i++) {
            // the window has a margin around the person: keep its central
            // 80% of width and 80% of height from 7% below its top
            const cv::Rect &r = rects[i];
            gentrack_detection d{};
            d.x = (float)((r.x + 0.1 * r.width) / scale);
            d.y = (float)((r.y + 0.07 * r.height) / scale);
            d.w = (float)(0.8 * r.width / scale);
            d.h = (float)(0.8 * r.height / scale);
            const double w = i < weights.size() ? weights[i] : 0.0;
            d.confidence = confidence(w);
            weight_min = std::min(weight_min, w);
            weight_max = std::max(weight_max, w);
            out.push_back(d);
        }
        found += out.size();
        seconds += std::chrono::duration<double>(Clock::now() - t0).count();
    }
};

// A video file read front to back. The first frame is read when it is opened,
// so a file OpenCV cannot decode is an error before anything is written.
struct VideoInput {
    std::string path;
    cv::VideoCapture cap;
    cv::Mat first;      // frame 1, until the first read hands it out
    int next = 1;       // the frame number the next read returns
    int count = 0;      // CAP_PROP_FRAME_COUNT, 0 when unknown; an estimate only
    int length = -1;    // the number of frames, once a read has found the end
    double fps = 0.0;   // CAP_PROP_FPS as reported
    explicit VideoInput(const std::string &p) : path(p)
    {
        std::error_code ec;
        if (fs::is_directory(p, ec))
            fail(p + ": is a directory, expected a video file");
        if (!fs::exists(p, ec))
            fail(p + ": no such file");
        // OpenCV's file backends in its order of priority, as CAP_ANY would
        // try them, but not gPhoto2: it looks for cameras on USB and leaks
        // libusb's device list, which the ASan build reports. Every backend
        // that refuses the file logs why: quiet while they try, one error of
        // ours instead.
        namespace lg = cv::utils::logging;
        const lg::LogLevel level = lg::setLogLevel(lg::LOG_LEVEL_SILENT);
        bool opened = false;
        for (const cv::VideoCaptureAPIs api : cv::videoio_registry::getStreamBackends())
            if (api != cv::CAP_GPHOTO2 && cap.open(p, api) && cap.isOpened()) {
                opened = true;
                break;
            }
        lg::setLogLevel(level);
        if (!opened)
            fail(p + ": cannot open as a video (not a video, or a format this OpenCV build cannot read)");
        if (!cap.read(first) || first.empty())
            fail(p + ": no frame could be read (an empty video, or a codec this OpenCV build lacks)");
        if (first.type() != CV_8UC3) // grey or 4-channel frames: the descriptors want BGR
            first = to_bgr(first);
        const double n = cap.get(cv::CAP_PROP_FRAME_COUNT);
        count = std::isfinite(n) && n >= 1 && n < INT_MAX ? (int)n : 0;
        fps = cap.get(cv::CAP_PROP_FPS);
    }
    static cv::Mat to_bgr(const cv::Mat &m)
    {
        cv::Mat out;
        if (m.channels() == 1)
            cv::cvtColor(m, out, cv::COLOR_GRAY2BGR);
        else if (m.channels() == 4)
            cv::cvtColor(m, out, cv::COLOR_BGRA2BGR);
        else
            out = m;
        if (out.depth() != CV_8U)
            out.convertTo(out, CV_8U);
        return out;
    }
    // Frame f (f >= next), decoded into img when pixels is set; false past the
    // end of the video. Frames before f are skipped without decoding.
    bool read(int f, bool pixels, cv::Mat &img)
    {
        if (next == 1) {
            next = 2;
            if (f == 1) {
                img = first;
                first.release();
                return true;
            }
            first.release();
        }
        for (; next < f; next++)
            if (!cap.grab()) {
                length = next - 1;
                return false;
            }
        const bool ok = pixels ? cap.read(img) && !img.empty() : cap.grab();
        if (!ok) {
            length = f - 1;
            return false;
        }
        next++;
        if (pixels && img.type() != CV_8UC3)
            img = to_bgr(img);
        return true;
    }
};

cv::Scalar id_colour(uint32_t id)
{
    // golden-ratio hues: neighbouring ids get distinct colours
    const double h = std::fmod(id * 0.618033988749895, 1.0) * 180.0;
    cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(h, 200, 255)), bgr;
    cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
    const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
    return cv::Scalar(c[0], c[1], c[2]);
}

void dashed_rect(cv::Mat &img, cv::Rect r, cv::Scalar c)
{
    const int dash = 8;
    auto line = [&](cv::Point a, cv::Point b) {
        const double len = std::hypot(b.x - a.x, b.y - a.y);
        for (double s = 0; s < len; s += 2 * dash) {
            const double e = std::min(len, s + dash);
            cv::line(img, a + (b - a) * (s / len), a + (b - a) * (e / len), c, 2);
        }
    };
    line(r.tl(), {r.x + r.width, r.y});
    line({r.x + r.width, r.y}, r.br());
    line(r.br(), {r.x, r.y + r.height});
    line({r.x, r.y + r.height}, r.tl());
}

// One step's camera motion as a --cmc-file line (none when nothing moved the
// tracks), after a comment that says where it came from.
void save_camera(gtk::CmcWriter &w, int frame, const gentrack_camera_report &cam)
{
    char text[160];
    if (cam.source == GENTRACK_CAMERA_FROM_CALLER)
        std::snprintf(text, sizeof text, "frame %d: given", frame);
    else if (cam.source == GENTRACK_CAMERA_FROM_BOXES)
        std::snprintf(text, sizeof text, "frame %d: estimated from the boxes: %u of %u tracks agree, residual %.3f box heights",
                      frame, cam.pairs, cam.tracks, (double)cam.residual);
    else
        std::snprintf(text, sizeof text, "frame %d: still (an estimate from %u of %u tracks, not applied)", frame,
                      cam.pairs, cam.tracks);
    w.comment(text);
    if (cam.motion.kind == GENTRACK_CAMERA_NONE)
        return;
    gtk::Motion m;
    m.none = false;
    m.projective = cam.motion.kind == GENTRACK_CAMERA_HOMOGRAPHY;
    for (int i = 0; i < (m.projective ? 9 : 6); i++)
        m.m[i] = cam.motion.m[i];
    w.write(frame, m);
}

void annotate(cv::Mat &img, const gentrack_result &res, int frame, double ms)
{
    // the association's clusters (the paper's Fig. 3): a tinted outline per
    // cluster with more than one track, in the colour of its id
    for (uint32_t c = 0; c < res.n_clusters; c++) {
        const gentrack_cluster &k = res.clusters[c];
        if (k.n_tracks < 2)
            continue;
        const cv::Rect r((int)std::lround(k.x) - 4, (int)std::lround(k.y) - 4, (int)std::lround(k.w) + 8,
                         (int)std::lround(k.h) + 8);
        const cv::Rect clip = r & cv::Rect(0, 0, img.cols, img.rows);
        if (clip.empty())
            continue;
        const cv::Scalar col = id_colour(1000u + k.id);
        cv::Mat roi = img(clip);
        cv::Mat tint(roi.size(), roi.type(), col);
        cv::addWeighted(roi, 0.85, tint, 0.15, 0.0, roi);
        cv::rectangle(img, r, col, 1, cv::LINE_AA);
        cv::putText(img, "group " + std::to_string(k.id) + " (" + std::to_string(k.n_tracks) + ")",
                    {clip.x + 2, clip.y + clip.height - 6}, cv::FONT_HERSHEY_SIMPLEX, 0.45, col, 1);
    }
    for (uint32_t i = 0; i < res.n_tracks; i++) {
        const gentrack_track &t = res.tracks[i];
        if (!t.confirmed)
            continue;
        const cv::Rect r((int)std::lround(t.x), (int)std::lround(t.y), (int)std::lround(t.w),
                         (int)std::lround(t.h));
        const cv::Scalar c = id_colour(t.id);
        if (t.kind == GENTRACK_TRACK_WEAK)
            dashed_rect(img, r, c);
        else
            cv::rectangle(img, r, c, 2);
        cv::putText(img, std::to_string(t.id), {r.x, std::max(12, r.y - 4)}, cv::FONT_HERSHEY_SIMPLEX,
                    0.6, c, 2);
    }
    char text[128];
    std::snprintf(text, sizeof text, "frame %d  tracker %.2f ms  tracks %u  clusters %u", frame, ms, res.n_tracks,
                  res.n_clusters);
    cv::putText(img, text, {12, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.8, {0, 0, 0}, 4);
    cv::putText(img, text, {12, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.8, {255, 255, 255}, 2);
}

struct Progress {
    bool enabled;
    Clock::time_point start = Clock::now();
    int total;            // 0: unknown (a video without a frame count)
    bool open = false;    // a line is on the terminal without its newline
    void update(int done)
    {
        if (!enabled || (done % 5 != 0 && done != total))
            return;
        const double el = std::chrono::duration<double>(Clock::now() - start).count();
        const double fps = el > 0 ? done / el : 0.0;
        if (total <= 0 || done > total) { // a video's frame count is an estimate
            std::fprintf(stderr, "\r%d frames  %.1f fps ", done, fps);
            open = true;
            return;
        }
        const double eta = fps > 0 ? (total - done) / fps : 0.0;
        const int width = 30, fill = (int)((double)done / total * width);
        std::fprintf(stderr, "\r[%.*s%*s] %d/%d frames  %.1f fps  ETA %.0fs ", fill,
                     "##############################", width - fill, "", done, total, fps, eta);
        open = done != total;
        if (!open)
            std::fprintf(stderr, "\n");
    }
    // After the last frame: ends the line when the run stopped short of total.
    void finish()
    {
        if (open)
            std::fprintf(stderr, "\n");
        open = false;
    }
};

double percentile(std::vector<double> v, double q)
{
    if (v.empty())
        return 0.0;
    std::sort(v.begin(), v.end());
    const size_t k = (size_t)std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5));
    return v[k];
}

// The smallest grid_cell with which an image of w x h pixels passes the
// library's grid label limit (0 when none does).
uint32_t smallest_grid_cell(const gentrack_config &base)
{
    gentrack_config c = base;
    for (c.grid_cell = 1; c.grid_cell <= std::min(c.image_width, c.image_height); c.grid_cell++)
        if (gentrack_config_validate(&c) != GENTRACK_ERR_CFG_GRID_CELL)
            return c.grid_cell;
    return 0;
}

// Library defaults, then the sequence's image size, the seed, the config
// file and --assoc; validated once, with an error that names where the
// offending value came from. hog_len is the appearance descriptor length
// (0: motion only).
gentrack_config make_config(const Options &o, const gtk::SeqInfo &seq, uint32_t hog_len)
{
    gentrack_config cfg;
    gentrack_config_default(&cfg);
    cfg.image_width = (uint32_t)seq.width;
    cfg.image_height = (uint32_t)seq.height;
    // durations and speeds are seconds in the library: the sequence's rate
    // makes them frame counts (clamped to the library's range; a rate out of
    // it is reported by validation below)
    cfg.frame_rate = (float)seq.frame_rate;
    cfg.descriptor_len = hog_len;
    if (hog_len > 0 && o.appearance != "hog-colour") {
        // HoG alone cannot tell two pedestrians apart well enough to decide
        // identity (docs/accuracy.md): the paper's use, eq.3's f_s only
        cfg.appearance_weight = 0.0f;
        cfg.reid_s = 0.0f;
    }
    if (o.have_seed)
        cfg.seed = o.seed;
    if (!o.config.empty())
        gtk::apply_config_file(o.config, cfg, false);
    if (o.have_assoc) // the flag wins over the config file
        cfg.assoc_mode = o.assoc_mode;
    if (hog_len > 0 && cfg.descriptor_len != hog_len)
        fail(o.config + ": descriptor_len = " + std::to_string(cfg.descriptor_len) + ", but the demo's " +
             o.appearance + " descriptor has " + std::to_string(hog_len) +
             " floats per box; leave descriptor_len out (the demo sets it) or run with --no-appearance");
    const gentrack_status st = gentrack_config_validate(&cfg);
    if (st == GENTRACK_OK)
        return cfg;
    // where the image size and frame rate came from: seqinfo.ini or the video
    const bool video = !o.input.empty();
    const std::string seqinfo = video ? o.input : (fs::path(o.seq) / "seqinfo.ini").string();
    const std::string image = std::to_string(cfg.image_width) + "x" + std::to_string(cfg.image_height);
    if (st == GENTRACK_ERR_CFG_GRID_CELL) {
        const uint32_t need = smallest_grid_cell(cfg);
        fail(seqinfo + ": the " + image + " image needs grid_cell >= " + std::to_string(need) +
             " (grid_cell = " + std::to_string(cfg.grid_cell) + " would exceed the occupancy grid's " +
             std::to_string(GENTRACK_GRID_LABEL_LIMIT) + " labels); set grid_cell in a --config file");
    }
    if (st == GENTRACK_ERR_CFG_IMAGE_SIZE)
        fail(seqinfo + (video ? ": frame size " : ": image size ") + image + ": " + gentrack_strerror(st));
    if (st == GENTRACK_ERR_CFG_FRAME_RATE && (o.config.empty() || cfg.frame_rate == (float)seq.frame_rate))
        fail(seqinfo + (video ? ": frame rate " : ": frameRate ") + std::to_string(seq.frame_rate) + ": " +
             gentrack_strerror(st));
    fail((o.config.empty() ? std::string("configuration") : o.config) + ": " + gentrack_strerror(st));
}

// This machine's physical memory in bytes, or 0 when it cannot be read.
size_t physical_memory()
{
    const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGESIZE);
    if (pages <= 0 || page <= 0)
        return 0;
    const unsigned long long bytes = (unsigned long long)pages * (unsigned long long)page;
    return bytes > SIZE_MAX ? SIZE_MAX : (size_t)bytes;
}

// The tracker in an arena of exactly gentrack_mem_size() bytes. An arena
// larger than the machine's physical memory is refused before any
// allocation (sanitizer allocators abort instead of throwing), and one the
// allocator still refuses is the same error: both name the size and origin.
gentrack_tracker *make_tracker(const gentrack_config &cfg, const Options &o, std::vector<uint64_t> &arena)
{
    const size_t need = gentrack_mem_size(&cfg);
    const std::string why = "cannot allocate the tracker's arena of " + std::to_string(need) +
                            " bytes (max_targets " + std::to_string(cfg.max_targets) + ", max_detections " +
                            std::to_string(cfg.max_detections) + ", particles " + std::to_string(cfg.particles) +
                            ", descriptor_len " + std::to_string(cfg.descriptor_len) +
                            (o.config.empty() ? "" : ", from " + o.config) + ")";
    const size_t phys = physical_memory();
    if (phys != 0 && need > phys)
        fail(why + ": this machine has " + std::to_string(phys) + " bytes");
    try {
        arena.assign((need + 7) / 8, 0);
    } catch (const std::bad_alloc &) {
        fail(why);
    }
    gentrack_tracker *trk = nullptr;
    if (gentrack_status st = gentrack_init(&trk, &cfg, arena.data(), need); st != GENTRACK_OK)
        fail(std::string("gentrack_init: ") + gentrack_strerror(st));
    return trk;
}

// True when a and b name the same existing file.
bool same_file(const std::string &a, const std::string &b)
{
    std::error_code ec;
    return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec);
}

int run(const Options &o)
{
    const auto io0 = Clock::now();
    const bool from_video = !o.input.empty();
    const bool detecting = !o.detector.empty();
    if (from_video && (same_file(o.input, o.out) || same_file(o.input, o.video) || same_file(o.input, o.save_det)))
        die("--input " + o.input + " is also an output file; name another --out, --video or --save-det");
    if (!o.cmc_file.empty() && (same_file(o.cmc_file, o.out) || same_file(o.cmc_file, o.video) ||
                                same_file(o.cmc_file, o.save_det)))
        die("--cmc-file " + o.cmc_file + " is also an output file; name another --out, --video or --save-det");

    // the source: a sequence folder (seqinfo.ini, img1/) or a video
    const fs::path seqdir(o.seq);
    gtk::SeqInfo seq;
    fs::path imgdir;
    bool have_images = true;
    std::unique_ptr<VideoInput> vin;
    if (from_video) {
        vin = std::make_unique<VideoInput>(o.input);
        seq.name = fs::path(o.input).stem().string();
        seq.width = vin->first.cols;
        seq.height = vin->first.rows;
        seq.seq_length = 0; // known once the video ends; no det.txt row is skipped for its frame
        if (std::isfinite(vin->fps) && vin->fps >= GENTRACK_FRAME_RATE_MIN && vin->fps <= GENTRACK_FRAME_RATE_MAX) {
            seq.frame_rate = vin->fps;
        } else {
            seq.frame_rate = 30.0;
            if (!o.print_config)
                std::cerr << "gentrack-demo: warning: " << o.input << ": the video reports a frame rate of " << vin->fps
                          << " (CAP_PROP_FPS); assuming 30 frames/s (set frame_rate in a --config file if wrong)\n";
        }
    } else {
        seq = gtk::read_seqinfo((seqdir / "seqinfo.ini").string());
        imgdir = seqdir / seq.im_dir;
        have_images = fs::is_directory(imgdir);
        if (detecting && !have_images)
            fail(imgdir.string() + ": no such folder; --detector " + o.detector + " needs the sequence's images");
        if (o.cmc && !have_images)
            fail(imgdir.string() + ": no such folder; --cmc estimates the camera motion from the sequence's images");
    }

    // camera motion: a file, the estimate from the images, or none
    const float cx = 0.5f * (float)seq.width, cy = 0.5f * (float)seq.height;
    gtk::CmcFile cmc_file;
    if (!o.cmc_file.empty()) {
        cmc_file = gtk::read_cmc_file(o.cmc_file, cx, cy, seq.seq_length);
        for (const auto &w : cmc_file.warnings)
            std::cerr << "gentrack-demo: warning: " << w << "\n";
    } else if (!o.cmc && !from_video && !o.quiet && !o.print_config) {
        // a gentrack-sim folder of a moving camera: say how to use its motion
        // (never picked up on its own: results must not depend on a stray file)
        const fs::path sim_cmc = seqdir / "cmc.txt";
        std::error_code ec;
        if (fs::is_regular_file(sim_cmc, ec)) {
            try {
                if (gtk::read_cmc_file(sim_cmc.string(), cx, cy, seq.seq_length).moves)
                    std::cerr << "gentrack-demo: hint: " << sim_cmc.string()
                              << " holds the camera's motion; --cmc-file " << sim_cmc.string()
                              << " compensates it (not used without the flag)\n";
            } catch (const gtk::ToolError &) {
                // not a motion file after all: no hint
            }
        }
    }
    std::unique_ptr<gtk::CmcEstimator> cmc_est;
    std::unique_ptr<gtk::CmcWriter> cmc_writer;
    if (o.cmc)
        cmc_est = std::make_unique<gtk::CmcEstimator>(o.cmc_model, o.cmc_width);

    // detections: a det.txt, or the detector in the frame loop
    gtk::DetFile dets;
    if (!detecting) {
        const std::string det_path = o.det.empty() ? (seqdir / "det" / "det.txt").string() : o.det;
        dets = gtk::read_detections(det_path, seq);
        for (const auto &w : dets.warnings)
            std::cerr << "gentrack-demo: warning: " << w << "\n";
    }
    std::unique_ptr<PeopleDetector> detector;
    if (detecting)
        detector = std::make_unique<PeopleDetector>(o.detector_width);
    double io_seconds = std::chrono::duration<double>(Clock::now() - io0).count();

    const bool appearance = have_images && !o.no_appearance;

    Appearance app;
    app.opencv = o.appearance == "hog-opencv";
    app.with_colour = o.appearance == "hog-colour";
    const gentrack_config cfg = make_config(o, seq, appearance ? (uint32_t)app.length() : 0u);
    if (o.print_config) {
        std::cout << gtk::format_config(cfg);
        return 0;
    }
    if ((uint32_t)dets.max_per_frame > cfg.max_detections)
        std::cerr << "gentrack-demo: warning: up to " << dets.max_per_frame
                  << " detections in a frame but max_detections = " << cfg.max_detections
                  << "; the tracker keeps the most confident and counts the rest\n";

    std::vector<uint64_t> arena;
    gentrack_tracker *trk = make_tracker(cfg, o, arena);
    app.out_len = cfg.descriptor_len;
    if (appearance && gentrack_set_appearance(trk, describe_cb, &app) != GENTRACK_OK)
        die("gentrack_set_appearance failed (descriptor_len is 0?)");
    if (!o.quiet) {
        const std::string length = from_video ? (vin->count > 0 ? std::to_string(vin->count) + " frames " : "")
                                              : std::to_string(seq.seq_length) + " frames ";
        const std::string source = from_video ? "the video's frames" : imgdir.string();
        char rate[32];
        std::snprintf(rate, sizeof rate, "%g", seq.frame_rate);
        std::cerr << "gentrack-demo: " << seq.name << (from_video ? " (video), " : ", ") << length << seq.width << "x"
                  << seq.height << " at " << rate << " frames/s, "
                  << (detecting ? "people from OpenCV's HOG detector"
                                : std::to_string(dets.rows.size()) + " detections")
                  << "; "
                  << (appearance ? o.appearance + " appearance from " + source
                                 : std::string(have_images ? "motion only (--no-appearance)"
                                                           : "no img1/ folder: running on motion alone"));
        if (!o.cmc_file.empty())
            std::cerr << "; camera motion from " << o.cmc_file << " (" << cmc_file.rows.size() << " lines)";
        if (o.cmc)
            std::cerr << "; camera motion estimated ("
                      << gtk::CmcEstimator::model_name(o.cmc_model) << ")";
        std::cerr << "\n";
    }

    // a video's length is known once it ends: read until then
    const int seq_last = from_video ? INT_MAX : seq.seq_length;
    const int first = o.first, last = o.last == 0 ? seq_last : std::min(o.last, seq_last);
    if (first > last)
        fail("--frames selects no frame of this " + std::to_string(seq.seq_length) + "-frame sequence");

    gtk::ResultsWriter writer(o.out);
    std::unique_ptr<gtk::ResultsWriter> det_writer;
    if (!o.save_det.empty())
        det_writer = std::make_unique<gtk::ResultsWriter>(o.save_det);
    if (!o.save_cmc.empty())
        cmc_writer = std::make_unique<gtk::CmcWriter>(o.save_cmc);
    std::unique_ptr<gtk::CmcWriter> camera_writer;
    if (!o.save_camera.empty())
        camera_writer = std::make_unique<gtk::CmcWriter>(o.save_camera);
    uint64_t estimated_steps = 0; // steps the library moved by its estimate from the boxes
    cv::VideoWriter video;
    if (!o.video.empty()) {
        const bool avi = fs::path(o.video).extension() == ".avi";
        const int fourcc = avi ? cv::VideoWriter::fourcc('M', 'J', 'P', 'G') : cv::VideoWriter::fourcc('m', 'p', '4', 'v');
        if (fs::path(o.video).has_parent_path())
            fs::create_directories(fs::path(o.video).parent_path());
        if (!video.open(o.video, fourcc, seq.frame_rate, cv::Size(seq.width, seq.height)))
            fail("cannot open video writer for '" + o.video + "'");
    }

    // frames to process, for the progress bar (a video's count is an estimate)
    const int known_last = from_video ? (vin->count > 0 ? std::min(last, vin->count) : (o.last ? last : 0)) : last;
    Progress progress{!o.quiet && isatty(STDERR_FILENO), Clock::now(), known_last >= first ? known_last - first + 1 : 0};
    std::vector<double> step_ms;
    uint32_t live_tracks = 0;
    std::set<uint32_t> ids_born, ids_confirmed, ids_reported;
    uint64_t dropped = 0, rejected = 0, refused = 0;
    const bool need_pixels = appearance || detecting || video.isOpened() || o.show || o.cmc;
    int prev_f = 0;              // the previous processed frame (0: none yet)
    uint64_t camera_steps = 0;   // steps given a camera motion
    uint64_t camera_skipped = 0; // tracks the library could not map (counters.camera_skipped)
    double cmc_seconds = 0.0;
    size_t cursor = 0; // the first det.txt row not yet handed to the tracker (rows sorted by frame)
    std::vector<gentrack_detection> fd;
    bool stopped_early = false; // by ESC or because no detection was left
    cv::Mat img;
    for (int k = 0; k <= last - first; k++) { // no overflow when last = INT_MAX
        const int f = first + k;
        const bool past_dets = !detecting && (dets.rows.empty() || dets.rows.back().frame < f);
        // after the last detection, once every track has ended, the remaining
        // frames cannot add a result row: stop, unless frames are drawn (a
        // video's first selected frame is read all the same: --frames past its
        // end is an error, as with a sequence)
        if (past_dets && live_tracks == 0 && !video.isOpened() && !o.show && !(from_video && k == 0)) {
            stopped_early = true;
            break;
        }
        if (from_video) {
            const auto t0 = Clock::now();
            if (!vin->read(f, need_pixels, img)) {
                if (f == first)
                    fail("--frames selects no frame of " + o.input + " (" + std::to_string(vin->length) +
                         " frames)");
                break;
            }
            if (need_pixels && (img.cols != seq.width || img.rows != seq.height))
                fail(o.input + ": frame " + std::to_string(f) + " is " + std::to_string(img.cols) + "x" +
                     std::to_string(img.rows) + ", frame 1 was " + std::to_string(seq.width) + "x" +
                     std::to_string(seq.height));
            io_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
        } else if (need_pixels) {
            const auto t0 = Clock::now();
            char name[32];
            std::snprintf(name, sizeof name, "%06d", f);
            const fs::path p = imgdir / (std::string(name) + seq.im_ext);
            img = have_images ? cv::imread(p.string(), cv::IMREAD_COLOR) : cv::Mat();
            if (have_images && img.empty())
                fail("cannot read image '" + p.string() + "'");
            if (!have_images)
                img = cv::Mat(seq.height, seq.width, CV_8UC3, cv::Scalar(40, 40, 40));
            io_seconds += std::chrono::duration<double>(Clock::now() - t0).count();
        }
        if (detecting) {
            detector->detect(img, fd);
            if (det_writer)
                for (const auto &d : fd)
                    det_writer->write_detection(f, d.x, d.y, d.w, d.h, d.confidence);
        } else {
            fd.clear();
            while (cursor < dets.rows.size() && dets.rows[cursor].frame < f)
                cursor++;
            for (; cursor < dets.rows.size() && dets.rows[cursor].frame == f; cursor++)
                fd.push_back(dets.rows[cursor].det);
        }
        if (appearance) {
            const auto h0 = Clock::now();
            app.set_frame(img);
            app.seconds += std::chrono::duration<double>(Clock::now() - h0).count();
        }
        // the camera's motion from the previous processed frame to this one
        // (none for the first: the tracker has no track to move yet)
        gtk::Motion motion;
        int cmc_line = 0;
        if (!o.cmc_file.empty() && prev_f > 0) {
            motion = cmc_file.between(prev_f, f, &cmc_line);
            // every line passed on its own; a product of several (--frames,
            // skipped frames) could still fail the library's test
            if (!gtk::motion_valid(motion, cx, cy))
                fail(o.cmc_file + ":" + std::to_string(cmc_line) + ": the motion from frame " +
                     std::to_string(prev_f) + " to frame " + std::to_string(f) +
                     " (the lines in between composed) is not a camera motion gentrack accepts");
        } else if (cmc_est) {
            const auto c0 = Clock::now();
            motion = cmc_est->estimate(img, fd);
            cmc_seconds += std::chrono::duration<double>(Clock::now() - c0).count();
            if (cmc_writer) {
                if (!motion.none)
                    cmc_writer->write(f, motion);
                else if (cmc_est->last_outcome() == gtk::CmcEstimator::kStill)
                    cmc_writer->comment("frame " + std::to_string(f) + ": still");
                else if (cmc_est->last_outcome() != gtk::CmcEstimator::kFirst)
                    cmc_writer->comment("frame " + std::to_string(f) + ": no estimate (" +
                                        gtk::CmcEstimator::outcome_name(cmc_est->last_outcome()) + ")");
            }
        }
        gentrack_frame in;
        gentrack_frame_init(&in);
        in.dets = fd.data();
        in.n_dets = (uint32_t)fd.size();
        in.frame = (uint32_t)f;
        in.camera = gtk::to_camera(motion);
        camera_steps += !motion.none;
        gentrack_result res;
        const double hog_before = app.seconds;
        const auto t0 = Clock::now();
        const gentrack_status st = gentrack_step_frame(trk, &in, &res);
        const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count() -
                          (app.seconds - hog_before) * 1e3;
        if (st != GENTRACK_OK)
            fail("frame " + std::to_string(f) + ": gentrack_step_frame: " + gentrack_strerror(st) +
                 (motion.none ? "" : " (with a camera motion)"));
        prev_f = f;
        estimated_steps += res.camera.source == GENTRACK_CAMERA_FROM_BOXES;
        if (camera_writer)
            save_camera(*camera_writer, f, res.camera);
        camera_skipped += res.counters.camera_skipped;
        step_ms.push_back(ms);
        live_tracks = res.n_tracks;
        dropped += res.counters.detections_dropped;
        rejected += res.counters.detections_rejected;
        refused += res.counters.births_refused;
        for (uint32_t i = 0; i < res.n_events; i++) {
            if (res.events[i].kind == GENTRACK_EVENT_BORN)
                ids_born.insert(res.events[i].id);
            if (res.events[i].kind == GENTRACK_EVENT_CONFIRMED)
                ids_confirmed.insert(res.events[i].id);
        }
        for (uint32_t i = 0; i < res.n_tracks; i++)
            if (res.tracks[i].reported) {
                writer.write(f, res.tracks[i]);
                ids_reported.insert(res.tracks[i].id);
            }
        if (video.isOpened() || o.show) {
            const auto v0 = Clock::now();
            annotate(img, res, f, ms);
            if (video.isOpened())
                video.write(img);
            if (o.show) {
                cv::imshow("gentrack-demo", img);
                if ((cv::waitKey(1) & 0xff) == 27) {
                    stopped_early = true;
                    break;
                }
            }
            io_seconds += std::chrono::duration<double>(Clock::now() - v0).count();
        }
        progress.update(f - first + 1);
    }
    progress.finish();
    writer.commit();
    if (det_writer)
        det_writer->commit();
    if (cmc_writer)
        cmc_writer->commit();
    if (camera_writer)
        camera_writer->commit();
    if (video.isOpened())
        video.release();
    // a det.txt that goes on after the video's last frame (not read to the end: unknown)
    if (from_video && !detecting && !stopped_early && vin->length >= 0 && !dets.rows.empty() &&
        dets.rows.back().frame > vin->length) {
        size_t after = 0;
        for (const auto &r : dets.rows)
            after += r.frame > vin->length;
        std::cerr << "gentrack-demo: warning: " << o.det << ": " << after << " detections in frames after the video's last ("
                  << vin->length << "), first at line " << dets.rows[dets.rows.size() - after].line << ": not used\n";
    }

    if (!o.quiet) {
        gentrack_diagnostics diag{};
        if (gentrack_get_diagnostics(trk, &diag) != GENTRACK_OK)
            die("gentrack_get_diagnostics failed");
        std::fprintf(stderr,
                     "frames %zu | tracks born %zu, confirmed %zu, ids in results %zu\n"
                     "tracker %.3f ms/frame median, %.3f p90 (without HoG) | HoG %.1f s (%llu boxes) | I/O %.1f s\n"
                     "arena %zu bytes | detections rejected %llu, dropped %llu | births refused %llu\n"
                     "results: %s%s%s\n",
                     step_ms.size(), ids_born.size(), ids_confirmed.size(), ids_reported.size(),
                     percentile(step_ms, 0.5), percentile(step_ms, 0.9), app.seconds,
                     (unsigned long long)app.boxes, io_seconds, diag.arena_bytes,
                     (unsigned long long)rejected, (unsigned long long)dropped, (unsigned long long)refused,
                     o.out.c_str(), o.video.empty() ? "" : "  video: ", o.video.c_str());
        if (detector)
            std::fprintf(stderr, "detector: HOG %.1f s, %.1f ms/frame, %llu people (%.2f per frame), SVM weights %.2f..%.2f%s%s\n",
                         detector->seconds, step_ms.empty() ? 0.0 : detector->seconds * 1e3 / (double)step_ms.size(),
                         (unsigned long long)detector->found,
                         step_ms.empty() ? 0.0 : (double)detector->found / (double)step_ms.size(),
                         detector->found ? detector->weight_min : 0.0, detector->found ? detector->weight_max : 0.0,
                         o.save_det.empty() ? "" : " | saved: ", o.save_det.c_str());
        if (cfg.camera_estimate != GENTRACK_CAMERA_ESTIMATE_OFF)
            std::fprintf(stderr, "camera: estimated from the boxes and applied in %llu of %zu steps%s%s\n",
                         (unsigned long long)estimated_steps, step_ms.size(),
                         o.save_camera.empty() ? "" : " | saved: ", o.save_camera.c_str());
        if (!o.cmc_file.empty())
            std::fprintf(stderr, "cmc: %s, a motion in %llu of %zu steps | tracks not mapped %llu\n",
                         o.cmc_file.c_str(), (unsigned long long)camera_steps, step_ms.size(),
                         (unsigned long long)camera_skipped);
        if (cmc_est) {
            const uint64_t tried = cmc_est->ms().size() - cmc_est->count(gtk::CmcEstimator::kFirst);
            std::string why;
            for (int k = gtk::CmcEstimator::kFewCorners; k < gtk::CmcEstimator::kOutcomes; k++) {
                const auto oc = (gtk::CmcEstimator::Outcome)k;
                if (cmc_est->count(oc))
                    why += std::string(why.empty() ? " (" : ", ") + gtk::CmcEstimator::outcome_name(oc) + " " +
                           std::to_string(cmc_est->count(oc));
            }
            if (!why.empty())
                why += ")";
            std::fprintf(stderr,
                         "cmc: estimated %s at %dx%d, %.1f ms/frame median, %.1f s | %llu frames: %llu moving, "
                         "%llu still (< %g px), %llu fell back to still%s | tracks not mapped %llu%s%s\n",
                         gtk::CmcEstimator::model_name(o.cmc_model),
                         cmc_est->work_width(), cmc_est->work_height(), percentile(cmc_est->ms(), 0.5), cmc_seconds,
                         (unsigned long long)tried, (unsigned long long)cmc_est->count(gtk::CmcEstimator::kOk),
                         (unsigned long long)cmc_est->count(gtk::CmcEstimator::kStill), cmc_est->params.still_px,
                         (unsigned long long)cmc_est->fallbacks(), why.c_str(),
                         (unsigned long long)camera_skipped, o.save_cmc.empty() ? "" : " | saved: ",
                         o.save_cmc.c_str());
        }
    }
    return 0;
}

} // namespace

int main(int argc, char **argv)
{
    try {
        return run(parse_args(argc, argv));
    } catch (const Fatal &e) {
        std::cerr << "gentrack-demo: " << e.what() << "\n";
        return e.code;
    } catch (const std::bad_alloc &) {
        std::cerr << "gentrack-demo: out of memory\n";
        return 1;
    } catch (const std::exception &e) {
        std::cerr << "gentrack-demo: " << e.what() << "\n";
        return 1;
    }
}
