// MOTChallenge files for the gentrack tools: seqinfo.ini, det.txt and the
// results file. Every error is a ToolError whose message names the file and,
// where there is one, the line, so a user can go straight to the problem.
//
// Numbers are parsed and printed independently of the C locale (std::from_chars
// and std::to_chars), so a GUI toolkit that calls setlocale() cannot turn
// "1.5" into a parse error or write "1,50" into a results file.
#ifndef GENTRACK_TOOLS_MOT_IO_HPP
#define GENTRACK_TOOLS_MOT_IO_HPP

#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "gentrack/gentrack.h"

namespace gtk {

// An error meant for the user. what() is already formatted as
// "path:line: message" or "path: message"; print it as is.
struct ToolError : std::runtime_error {
    explicit ToolError(const std::string &message) : std::runtime_error(message) {}
};

// The lines of a text file, without their "\n" or "\r\n" ends and without a
// UTF-8 byte order mark. ToolError "path: ..." when it is missing, a
// directory or unreadable.
std::vector<std::string> read_text_lines(const std::string &path);

// The number parsers of read_detections, for other line-based files: a
// complete decimal number ("12", "-3.5e2", "nan", "inf", an optional '+'),
// locale-independent; and an integer ("12", or integral "12.0", "1.2e1";
// clamped to +-1e18). false when s is not one.
bool parse_number(std::string_view s, double &out);
bool parse_integer(std::string_view s, long long &out);

// ---- seqinfo.ini ------------------------------------------------------------

// The [Sequence] section of a MOTChallenge seqinfo.ini.
struct SeqInfo {
    std::string name;           // name; defaults to the folder holding seqinfo.ini
    std::string im_dir = "img1"; // imDir, relative to that folder
    std::string im_ext = ".jpg"; // imExt (a missing leading '.' is added)
    double frame_rate = 30.0;   // frameRate, frames per second (fractional rates kept: 29.97)
    int seq_length = 0;         // seqLength, frames (required, > 0)
    int width = 0;              // imWidth, pixels (required, 1..GENTRACK_IMAGE_LIMIT)
    int height = 0;             // imHeight, pixels (required, 1..GENTRACK_IMAGE_LIMIT)
};

// Reads seqinfo.ini. Keys are matched without regard to case, keys of other
// sections and unknown keys are ignored, a repeated key keeps its last value.
// Throws ToolError for: a missing or unreadable file; a malformed INI line
// ("path:line: ..."); no [Sequence] section; a missing required key; a value
// that is not a number, not positive, or (imWidth, imHeight) larger than
// GENTRACK_IMAGE_LIMIT; a frameRate that is not a number in [0.5, 1e6]
// ("path:line: seqLength = 'abc' is not an integer", naming the key).
// Integral spellings such as "600.0" are accepted for the integer keys.
SeqInfo read_seqinfo(const std::string &path);

// ---- det.txt ----------------------------------------------------------------

struct DetRow {
    int frame;                  // 1-based
    gentrack_detection det;     // x, y, w, h, confidence as in the file; class_id 0
    int line;                   // 1-based line in the file
};

struct DetFile {
    std::vector<DetRow> rows;          // usable rows, stably sorted by frame
    std::vector<std::string> warnings; // one aggregated message per kind (see below)
    int frames_with_dets = 0;          // distinct frames with at least one row
    int max_per_frame = 0;             // most rows in one frame (size max_detections with it)
};

/*
 * Reads a MOTChallenge detection file. One detection per line:
 *
 *     frame,id,x,y,w,h,conf[,anything...]
 *
 * fields separated by commas with optional spaces or tabs around them; blank
 * lines and lines whose first non-blank character is '#' are ignored; "\r\n"
 * line ends and a UTF-8 byte order mark are accepted. id and the fields after
 * conf are not used (they may be anything). Numbers use '.' as the decimal
 * point whatever the locale; "nan" and "inf" are read as numbers.
 *
 * Policy, row by row (the first matching rule applies):
 *
 *   problem                                        action
 *   ---------------------------------------------  ---------------------------
 *   fewer than 7 fields                            fatal  "path:line: ..."
 *   a field among the first 7 is not a number      fatal  "path:line: ..."
 *   frame is not an integer ("3.5"; "3.0" is 3)    fatal  "path:line: ..."
 *   frame < 1                                      fatal  "path:line: ..."
 *   frame > seq.seq_length                         warning, row skipped
 *   x, y, w, h or conf is NaN or infinite          warning, row skipped
 *   w <= 0 or h <= 0                               warning, row skipped
 *   box entirely outside the image: x + w <= 0,    warning, row skipped
 *     y + h <= 0, x >= width or y >= height
 *   box partly outside the image                   kept (the library clips)
 *   conf outside [0, 1]                            kept (the library reads it by score_scale), warning
 *   frames not in increasing order                 rows stably sorted, warning
 *   no usable row at all (or an empty file)        fatal  "path: no detections ..."
 *   missing or unreadable file                     fatal  "path: ..."
 *
 * Warnings are aggregated: at most one message per kind, with the count and
 * the first line, e.g.
 *   "det.txt: skipped 3 boxes with NaN or infinite values (first at line 17)".
 * They come in the order of the table. A seq.seq_length, seq.width or
 * seq.height <= 0 disables the check that uses it.
 */
DetFile read_detections(const std::string &path, const SeqInfo &seq);

// The detections of one frame.
struct FrameDets {
    int frame;                             // 1-based
    std::vector<gentrack_detection> dets;  // in file order
};

// Detections grouped by frame: one element per frame that has a detection,
// by increasing frame, in file order within a frame (none is empty); rows in
// frames after seq_length are left out, so a tool can process a prefix
// (seq_length <= 0 means no limit). Frames between two elements, and after
// the last, have no detections. Memory follows the detections (the rows and
// the distinct frames), never the frame numbers: a row at frame 2e9 costs
// what a row at frame 2 does, whatever seqLength a seqinfo.ini claims.
std::vector<FrameDets> by_frame(const DetFile &file, int seq_length);

// ---- results ------------------------------------------------------------------

/*
 * Writes a MOTChallenge results file, one line per reported box:
 *
 *     frame,id,x,y,w,h,conf,-1,-1,-1        (x, y, w, h with 2 decimals, conf with 3)
 *
 * Lines go to path + ".partial"; commit() flushes and closes it, checks every
 * write succeeded and renames it to path (replacing an older file). If commit()
 * is never called (an exception, an early return) the destructor deletes the
 * .partial file, so an interrupted run never leaves a truncated file that looks
 * like a complete result. The parent directory is created if missing.
 * Every failure is a ToolError naming path.
 */
// A file written under PATH.partial and renamed to PATH by commit(), so a
// reader never sees half a file: destroyed without commit() (an error, an
// exception), the partial file is removed. The parent folder is created.
// Throws ToolError naming PATH for every failure.
class PartialFile {
public:
    explicit PartialFile(const std::string &path);
    ~PartialFile();
    PartialFile(const PartialFile &) = delete;
    PartialFile &operator=(const PartialFile &) = delete;

    // Appends s. Throws after commit() or on a write error.
    void put(const std::string &s);
    // Flush, check, close, rename to path().
    void commit();

    const std::string &path() const { return path_; }
    const std::string &partial_path() const { return partial_; }
    bool committed() const { return committed_; }

private:
    std::string path_;
    std::string partial_;
    std::FILE *file_ = nullptr;
    bool committed_ = false;
};

class ResultsWriter {
public:
    explicit ResultsWriter(const std::string &path);
    ResultsWriter(const ResultsWriter &) = delete;
    ResultsWriter &operator=(const ResultsWriter &) = delete;

    // One box. Throws ToolError for a non-finite value or after commit().
    void write(int frame, uint32_t id, float x, float y, float w, float h, float conf);
    // One track of a gentrack_result (its box and confidence).
    void write(int frame, const gentrack_track &track);
    // One detection as a det.txt row, frame,-1,x,y,w,h,conf,-1,-1,-1, which
    // read_detections reads back (the demo's --save-det).
    void write_detection(int frame, float x, float y, float w, float h, float conf);

    // Finishes the file: flush, check, close, rename to path().
    void commit();

    const std::string &path() const { return file_.path(); }
    const std::string &partial_path() const { return file_.partial_path(); }
    std::size_t rows() const { return rows_; }
    bool committed() const { return file_.committed(); }

private:
    void write_row(int frame, long long id, float x, float y, float w, float h, float conf);
    PartialFile file_;
    std::size_t rows_ = 0;
};

} // namespace gtk

#endif
