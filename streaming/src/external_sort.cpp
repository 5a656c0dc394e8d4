#include "convect/streaming/external_sort.hpp"

#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <queue>

#include "convect/core/error.hpp"
#include "convect/core/scratch_file.hpp"

namespace convect::streaming {
namespace {

/// A point and its position in the file: sorting by (coordinate, position) is a stable sort.
struct Record {
  core::Vec3 point;
  std::uint64_t position;
};

/// The sorted order: by coordinate along the axis, ties by position.
struct Earlier {
  Axis axis;
  bool operator()(const Record& a, const Record& b) const {
    const double ka = coordinate(a.point, axis), kb = coordinate(b.point, axis);
    return ka != kb ? ka < kb : a.position < b.position;
  }
};

/// Writes records to a new zstd-compressed scratch file in `tmp_dir` (core/scratch_file.hpp:
/// nameless, so no run outlives the process), as they come.
class RunWriter {
 public:
  explicit RunWriter(const std::string& tmp_dir)
      : tmp_dir_(tmp_dir),
        file_(core::open_scratch_file((std::filesystem::path(tmp_dir) / "convect-sort-").string(), tmp_dir)),
        cctx_(ZSTD_createCCtx()),
        out_(ZSTD_CStreamOutSize()) {
    ZSTD_CCtx_setParameter(cctx_, ZSTD_c_compressionLevel, 1);
    ZSTD_CCtx_setParameter(cctx_, ZSTD_c_windowLog, kWindowLog);
  }
  ~RunWriter() { ZSTD_freeCCtx(cctx_); }
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void add(const Record* records, std::size_t n) { compress({records, n * sizeof(Record), 0}, ZSTD_e_continue); }

  /// The run, rewound for reading.
  core::ScratchFile finish() {
    compress({nullptr, 0, 0}, ZSTD_e_end);
    if (std::fflush(file_.get()) != 0) fail();
    std::rewind(file_.get());
    return std::move(file_);
  }

  /// The compression window: a reader holds it, and a merge holds a reader per run.
  static constexpr int kWindowLog = 17;

 private:
  void compress(ZSTD_inBuffer in, ZSTD_EndDirective mode) {
    for (bool done = false; !done;) {
      ZSTD_outBuffer o{out_.data(), out_.size(), 0};
      const std::size_t left = ZSTD_compressStream2(cctx_, &o, &in, mode);
      if (ZSTD_isError(left) || std::fwrite(out_.data(), 1, o.pos, file_.get()) != o.pos) fail();
      done = mode == ZSTD_e_end ? left == 0 : in.pos == in.size;
    }
  }
  [[noreturn]] void fail() const {
    throw core::OutputError(tmp_dir_, "cannot write a temporary sort file (disk full?)");
  }

  std::string tmp_dir_;
  core::ScratchFile file_;
  ZSTD_CCtx* cctx_;
  std::vector<char> out_;
};

/// Reads a run back, record by record.
class RunReader {
 public:
  /// Takes over a run as RunWriter::finish() returns it; `tmp_dir` is named in errors.
  RunReader(core::ScratchFile file, const std::string& tmp_dir) : tmp_dir_(tmp_dir), file_(std::move(file)) {
    dctx_ = ZSTD_createDCtx();
    in_.resize(ZSTD_DStreamInSize());
    records_.resize(1024);
  }
  ~RunReader() { ZSTD_freeDCtx(dctx_); }
  RunReader(const RunReader&) = delete;
  RunReader& operator=(const RunReader&) = delete;

  /// The next record, or false at the end of the run.
  bool next(Record& r) {
    if (at_ == count_ && !refill()) return false;
    r = records_[at_++];
    return true;
  }

 private:
  /// Fills the record buffer: decompresses until it is full or the run is exhausted.
  bool refill() {
    ZSTD_outBuffer out{records_.data(), records_.size() * sizeof(Record), 0};
    while (out.pos < out.size) {
      if (in_buf_.pos == in_buf_.size && !eof_) {
        const std::size_t n = std::fread(in_.data(), 1, in_.size(), file_.get());
        eof_ = n == 0;
        in_buf_ = {in_.data(), n, 0};
      }
      const std::size_t before = out.pos;
      if (ZSTD_isError(ZSTD_decompressStream(dctx_, &out, &in_buf_)))
        throw core::OutputError(tmp_dir_, "a temporary sort file is corrupt");
      if (eof_ && out.pos == before) break;  // nothing left in the file nor in zstd's buffers
    }
    if (out.pos % sizeof(Record) != 0) throw core::OutputError(tmp_dir_, "a temporary sort file is truncated");
    count_ = out.pos / sizeof(Record);
    at_ = 0;
    return count_ > 0;
  }

  std::string tmp_dir_;
  core::ScratchFile file_;
  ZSTD_DCtx* dctx_;
  std::vector<char> in_;
  ZSTD_inBuffer in_buf_{nullptr, 0, 0};
  std::vector<Record> records_;
  std::size_t at_ = 0, count_ = 0;
  bool eof_ = false;
};

/// Sorted runs merged into one sorted sequence. Positions differ, so (key, position) orders
/// every record: the order of the runs does not matter.
class Merge {
 public:
  Merge(std::vector<core::ScratchFile> runs, Axis axis, const std::string& tmp_dir) : heads_(Later{axis}) {
    for (core::ScratchFile& f : runs) {
      readers_.push_back(std::make_unique<RunReader>(std::move(f), tmp_dir));
      Record r;
      if (readers_.back()->next(r)) heads_.push({r, readers_.size() - 1});
    }
  }

  /// The next record, or false at the end.
  bool next(Record& r) {
    if (heads_.empty()) return false;
    const Head h = heads_.top();
    heads_.pop();
    r = h.record;
    Record following;
    if (readers_[h.run]->next(following)) heads_.push({following, h.run});
    return true;
  }

 private:
  struct Head {
    Record record;
    std::size_t run;
  };
  struct Later {
    Axis axis;
    bool operator()(const Head& a, const Head& b) const { return Earlier{axis}(b.record, a.record); }
  };
  std::vector<std::unique_ptr<RunReader>> readers_;
  std::priority_queue<Head, std::vector<Head>, Later> heads_;
};

/// What a run's reader holds (its input buffer, zstd's window and state, a buffer of records),
/// as measured, rounded up: a merge of k runs takes k of these.
constexpr std::uint64_t kReaderBytes = 512 * 1024;

}  // namespace

PointSource file_points(std::unique_ptr<core::PointReader> reader, const char* stage, core::ProgressCallback progress) {
  return [reader = std::shared_ptr<core::PointReader>(std::move(reader)), stage, progress = std::move(progress),
          batch = std::make_shared<core::PointBatch>()](std::vector<core::Vec3>& out, std::size_t max) {
    reader->read(*batch, max);
    out.swap(batch->points);
    if (progress) progress({stage, reader->bytes_read(), reader->file_size()});
    return out.size();
  };
}

PointSource memory_points(std::shared_ptr<const std::vector<core::Vec3>> points) {
  return [points = std::move(points), at = std::size_t{0}](std::vector<core::Vec3>& out, std::size_t max) mutable {
    const std::size_t n = std::min(max, points->size() - at);
    out.assign(points->begin() + at, points->begin() + at + n);
    at += n;
    return n;
  };
}

std::string default_sort_folder() {
  std::error_code ec;
  const std::filesystem::path folder = std::filesystem::temp_directory_path(ec);
  if (ec) {
    const char* tmpdir = std::getenv("TMPDIR");
    throw core::OutputError(tmpdir ? tmpdir : "/tmp", "the system's temporary folder (TMPDIR) for sorting: " + ec.message() +
                                                          " (give a folder with --tmp-dir)");
  }
  return folder.string();
}

struct ExternalSort::State {
  std::vector<Record> memory_run;  // the whole input, when it fits in one run
  std::size_t memory_at = 0;
  std::unique_ptr<Merge> merge;  // else the runs' final merge
  std::size_t runs = 1;
  std::uint64_t points = 0;
};

ExternalSort::ExternalSort(const std::string& input, std::optional<core::PointFormat> format, Axis axis,
                           const std::string& tmp_dir, std::uint64_t memory_limit_bytes,
                           const core::ProgressCallback& progress)
    : ExternalSort(file_points(core::open_point_reader(input, format), "sort", progress), axis, tmp_dir,
                   memory_limit_bytes) {
  if (state_->points == 0) throw core::InputError(input, "", "no points");
}

ExternalSort::ExternalSort(const PointSource& source, Axis axis, const std::string& tmp_dir,
                           std::uint64_t memory_limit_bytes)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  // Half the limit for the run being filled (sorted in place), half for the merges: runs are
  // merged as soon as `fan_in` wait at one level (a level-k run holds fan_in^k sorted runs), so
  // a merge never holds more than fan_in readers, nor the process more open files than the levels
  // hold (fan_in - 1 each).
  const std::size_t capacity = std::max<std::uint64_t>(1024, memory_limit_bytes / (2 * sizeof(Record)));
  const std::size_t fan_in = std::clamp<std::uint64_t>(memory_limit_bytes / (2 * kReaderBytes), 2, 64);
  std::vector<std::vector<core::ScratchFile>> levels;
  auto merge_into_one = [&](std::vector<core::ScratchFile> runs) {
    Merge merge(std::move(runs), axis, tmp_dir);
    RunWriter out(tmp_dir);
    std::vector<Record> buffer;
    buffer.reserve(4096);
    for (Record r; merge.next(r);) {
      buffer.push_back(r);
      if (buffer.size() == buffer.capacity()) {
        out.add(buffer.data(), buffer.size());
        buffer.clear();
      }
    }
    out.add(buffer.data(), buffer.size());
    return out.finish();
  };
  auto add_run = [&](core::ScratchFile file) {
    for (std::size_t level = 0;; ++level) {
      if (levels.size() == level) levels.emplace_back();
      levels[level].push_back(std::move(file));
      if (levels[level].size() < fan_in) return;
      file = merge_into_one(std::move(levels[level]));
      levels[level].clear();
    }
  };
  std::vector<Record> run;
  run.reserve(std::min<std::size_t>(capacity, 1u << 20));
  std::size_t written = 0;
  auto flush = [&] {
    std::sort(run.begin(), run.end(), Earlier{axis});
    if (written++ == 0) {  // --tmp-dir may name a folder still to make
      std::error_code ec;
      std::filesystem::create_directories(tmp_dir, ec);
      if (ec) throw core::OutputError(tmp_dir, "cannot create the folder for sorting: " + ec.message());
    }
    RunWriter writer(tmp_dir);
    writer.add(run.data(), run.size());
    add_run(writer.finish());
    run.clear();
  };
  std::vector<core::Vec3> batch;
  while (source(batch, 1u << 16) > 0) {
    for (const core::Vec3& p : batch) {
      if (run.size() == capacity) flush();
      run.push_back({p, s.points++});
    }
  }
  if (written == 0) {
    std::sort(run.begin(), run.end(), Earlier{axis});
    s.memory_run = std::move(run);
    return;
  }
  if (!run.empty()) flush();
  std::vector<Record>().swap(run);
  s.runs = written;
  // The final merge takes at most fan_in runs: the lowest levels' (the shortest) are merged
  // into one first where more wait.
  std::vector<core::ScratchFile> last;
  std::size_t waiting = 0;
  for (const auto& level : levels) waiting += level.size();
  for (auto& level : levels) {
    for (core::ScratchFile& f : level) last.push_back(std::move(f));
    waiting -= level.size();
    if (last.size() + waiting > fan_in && last.size() > 1) {
      core::ScratchFile one = merge_into_one(std::move(last));
      last.clear();
      last.push_back(std::move(one));
    }
  }
  s.merge = std::make_unique<Merge>(std::move(last), axis, tmp_dir);
}

ExternalSort::~ExternalSort() = default;

std::size_t ExternalSort::read(std::vector<core::Vec3>& out, std::vector<std::uint32_t>& positions, std::size_t max) {
  State& s = *state_;
  out.clear();
  positions.clear();
  if (!s.merge) {
    for (; out.size() < max && s.memory_at < s.memory_run.size(); ++s.memory_at) {
      out.push_back(s.memory_run[s.memory_at].point);
      positions.push_back(static_cast<std::uint32_t>(s.memory_run[s.memory_at].position));
    }
    if (s.memory_at == s.memory_run.size()) {  // all given out: its memory serves what follows
      std::vector<Record>().swap(s.memory_run);
      s.memory_at = 0;
    }
    return out.size();
  }
  for (Record r; out.size() < max && s.merge->next(r);) {
    out.push_back(r.point);
    positions.push_back(static_cast<std::uint32_t>(r.position));
  }
  return out.size();
}

std::size_t ExternalSort::runs() const { return state_->runs; }
std::uint64_t ExternalSort::points() const { return state_->points; }

}  // namespace convect::streaming
