// gentrack-sim: writes a simulated MOTChallenge sequence (ground truth,
// detections and optionally rendered frames). The model is in scene_sim.hpp.
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <iomanip>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>

#include <unistd.h>

#include "scene_sim.hpp"

namespace {

const char *const kUsage =
    "usage: gentrack-sim --out DIR [--preset NAME] [--frames N] [--targets N] [--seed N]\n"
    "                    [--images] [--width W] [--height H] [--fps F] [--quiet]\n"
    "\n"
    "Simulates people walking in front of a camera and writes a MOTChallenge\n"
    "sequence folder:\n"
    "  DIR/seqinfo.ini      [Sequence] name, imDir, frameRate, seqLength, imWidth, imHeight, imExt\n"
    "  DIR/gt/gt.txt        frame,id,x,y,w,h,1,1,visibility\n"
    "  DIR/det/det.txt      frame,-1,x,y,w,h,confidence,-1,-1,-1\n"
    "  DIR/cmc.txt          frame,h11,h12,h13,h21,h22,h23,h31,h32,h33: the camera motion, the homography\n"
    "                       taking the previous frame's pixels of the ground to this frame's\n"
    "  DIR/cmc_affine.txt   frame,a11,a12,a13,a21,a22,a23: its least-squares affine over the image\n"
    "                       (both: one line per frame; identity for frame 1 and for a still camera)\n"
    "  DIR/img1/000001.jpg  ... with --images\n"
    "The same options and seed always give the same files.\n"
    "\n"
    "options:\n"
    "  --out DIR        the sequence folder (created if missing; required)\n"
    "  --preset NAME    street (default): 1920x1080, 30 fps, 600 frames, ~40 people\n"
    "                   robot: 640x480, 15 fps, 300 frames, ~8 people near a low camera\n"
    "                   crowd: 1920x1080, 25 fps, 500 frames, ~240 people\n"
    "                   robot-moving: robot's people from a camera on a robot driving at 1 m/s\n"
    "                     and sweeping +-20 degrees (static ground moves ~11.5 px/frame)\n"
    "                   street-pan: street's people from a camera panning +-20 degrees\n"
    "                     (static ground moves ~6.5 px/frame)\n"
    "  --frames N       sequence length (overrides the preset's)\n"
    "  --targets N      people in the scene on average (overrides the preset's; 0 is allowed)\n"
    "  --seed N         random seed, decimal or 0x hex (default 1)\n"
    "  --images         also render the frames as JPEG images (slower)\n"
    "  --width W        image width; a wider image shows more ground\n"
    "  --height H       image height; the scene scales with it\n"
    "  --fps F          frame rate (motion is in metres per second, so it stays realistic)\n"
    "  --quiet          no progress on stderr\n"
    "  --help           this text\n"
    "\n"
    "Exit status: 0 on success, 2 for a bad command line, 1 when writing fails.\n";

struct UsageError : std::runtime_error {
    explicit UsageError(const std::string &m) : std::runtime_error(m) {}
};

uint64_t parse_u64(const std::string &flag, const std::string &text, uint64_t lo, uint64_t hi)
{
    const char *b = text.data(), *e = text.data() + text.size();
    int base = 10;
    if (text.size() > 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) {
        b += 2;
        base = 16;
    }
    if (!text.empty() && text[0] == '-' && text.find_first_not_of("-0123456789") == std::string::npos && text.size() > 1)
        throw UsageError(flag + ": must be at least " + std::to_string(lo) + " (got " + text + ")");
    uint64_t v = 0;
    const auto res = std::from_chars(b, e, v, base);
    if (text.empty() || res.ptr != e || res.ec == std::errc::invalid_argument)
        throw UsageError(flag + ": '" + text + "' is not a whole number");
    if (res.ec == std::errc::result_out_of_range || v > hi)
        throw UsageError(flag + ": " + text + " is too large (at most " + std::to_string(hi) + ")");
    if (v < lo)
        throw UsageError(flag + ": must be at least " + std::to_string(lo) + " (got " + text + ")");
    return v;
}

double parse_double(const std::string &flag, const std::string &text, double lo, double hi)
{
    double v = 0;
    const char *b = text.data(), *e = text.data() + text.size();
    const auto res = std::from_chars(b, e, v);
    if (text.empty() || res.ptr != e || res.ec != std::errc() || !std::isfinite(v))
        throw UsageError(flag + ": '" + text + "' is not a number");
    if (!(v > lo) || v > hi)
        throw UsageError(flag + ": must be above " + std::to_string((int)lo) + " and at most " +
                         std::to_string((int)hi) + " (got " + text + ")");
    return v;
}

} // namespace

int main(int argc, char **argv)
{
    std::string out, preset_name = "street";
    std::optional<uint64_t> frames, targets, width, height;
    std::optional<double> fps;
    uint64_t seed = 1;
    bool images = false, quiet = false;
    gtk::SimParams p;
    try {
        for (int i = 1; i < argc; i++) {
            std::string a = argv[i];
            std::optional<std::string> inline_value;
            const size_t eq = a.find('=');
            if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
                inline_value = a.substr(eq + 1);
                a = a.substr(0, eq);
            }
            auto value = [&]() -> std::string {
                if (inline_value)
                    return *inline_value;
                if (i + 1 >= argc)
                    throw UsageError(a + " needs a value");
                return argv[++i];
            };
            auto no_value = [&]() {
                if (inline_value)
                    throw UsageError(a + " takes no value");
            };
            if (a == "--help" || a == "-h") {
                std::cout << kUsage;
                return 0;
            } else if (a == "--out") {
                out = value();
                if (out.empty())
                    throw UsageError("--out: the folder name is empty");
            } else if (a == "--preset") {
                preset_name = value();
            } else if (a == "--frames") {
                frames = parse_u64(a, value(), 1, 10000000);
            } else if (a == "--targets") {
                targets = parse_u64(a, value(), 0, 10000);
            } else if (a == "--seed") {
                seed = parse_u64(a, value(), 0, UINT64_MAX);
            } else if (a == "--width") {
                width = parse_u64(a, value(), 16, GENTRACK_IMAGE_LIMIT);
            } else if (a == "--height") {
                height = parse_u64(a, value(), 16, GENTRACK_IMAGE_LIMIT);
            } else if (a == "--fps") {
                fps = parse_double(a, value(), 0, 1000);
            } else if (a == "--images") {
                no_value();
                images = true;
            } else if (a == "--quiet" || a == "-q") {
                no_value();
                quiet = true;
            } else {
                throw UsageError("unknown option '" + a + "'");
            }
        }
        if (out.empty())
            throw UsageError("--out DIR is required");
        try {
            p = gtk::preset(preset_name);
        } catch (const std::invalid_argument &e) {
            throw UsageError(std::string("--preset: ") + e.what());
        }
        if (frames)
            p.frames = (int)*frames;
        if (targets)
            p.targets = (int)*targets;
        if (fps) {
            if (*fps < 0.1)
                throw UsageError("--fps: must be at least 0.1");
            p.fps = *fps;
        }
        if (width || height)
            gtk::set_image_size(p, width ? (int)*width : p.width, height ? (int)*height : p.height);
        try {
            gtk::validate(p);
        } catch (const std::invalid_argument &e) {
            throw UsageError(e.what());
        }
    } catch (const UsageError &e) {
        std::cerr << "gentrack-sim: " << e.what() << " (see --help)\n";
        return 2;
    }

    try {
        std::ostream *progress = (!quiet && isatty(STDERR_FILENO)) ? &std::cerr : nullptr;
        const gtk::SequenceSummary s = gtk::write_sequence(out, p, seed, images, progress);
        std::cout << "gentrack-sim: wrote " << s.frames << " frames of preset '" << p.name << "' (" << p.width
                  << "x" << p.height << ", " << p.fps << " fps, seed " << seed << "): " << s.people
                  << " people (at most " << s.max_at_once << " at once), " << s.gt_rows << " gt boxes, "
                  << s.detections << " detections" << (images ? ", images" : "");
        if (gtk::camera_moves(p))
            std::cout << ", camera moving the ground " << std::fixed << std::setprecision(1) << s.camera_px
                      << " px/frame on average (at most " << s.camera_px_max << ")";
        std::cout << " -> " << out << "\n";
    } catch (const std::exception &e) {
        std::cerr << "gentrack-sim: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
