#include "convect/streaming/external_sort.hpp"

#include <zstd.h>

#include <algorithm>
#include <cstdio>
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

double key(const Record& r, Axis a) { return coordinate(r.point, a); }

/// Writes records to a new zstd-compressed scratch file in `tmp_dir` (core/scratch_file.hpp:
/// nameless, so no run outlives the process) and returns it, rewound.
core::ScratchFile write_run(const std::string& tmp_dir, const std::vector<Record>& records) {
  core::ScratchFile f = core::open_scratch_file((std::filesystem::path(tmp_dir) / "convect-sort-").string(), tmp_dir);
  ZSTD_CCtx* cctx = ZSTD_createCCtx();
  ZSTD_CCtx_setParameter(cctx, ZSTD_c_compressionLevel, 1);
  std::vector<char> out(ZSTD_CStreamOutSize());
  ZSTD_inBuffer in{records.data(), records.size() * sizeof(Record), 0};
  bool ok = true;
  for (bool done = false; !done && ok;) {
    ZSTD_outBuffer o{out.data(), out.size(), 0};
    const std::size_t left = ZSTD_compressStream2(cctx, &o, &in, ZSTD_e_end);
    ok = !ZSTD_isError(left) && std::fwrite(out.data(), 1, o.pos, f.get()) == o.pos;
    done = left == 0;
  }
  ZSTD_freeCCtx(cctx);
  if (!ok || std::fflush(f.get()) != 0)
    throw core::OutputError(tmp_dir, "cannot write a temporary sort file (disk full?)");
  std::rewind(f.get());
  return f;
}

/// Reads a run back, record by record.
class RunReader {
 public:
  /// Takes over a run as write_run() returns it; `tmp_dir` is named in errors.
  RunReader(core::ScratchFile file, const std::string& tmp_dir) : tmp_dir_(tmp_dir), file_(std::move(file)) {
    dctx_ = ZSTD_createDCtx();
    in_.resize(ZSTD_DStreamInSize());
    records_.resize(4096);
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

}  // namespace

struct ExternalSort::State {
  Axis axis;
  std::vector<Record> memory_run;  // the whole input, when it fits in one run
  std::size_t memory_at = 0;
  std::vector<std::unique_ptr<RunReader>> readers;  // one per run written, in order
  struct Head {
    Record record;
    std::size_t run;
  };
  struct Later {
    Axis axis;
    bool operator()(const Head& a, const Head& b) const {
      const double ka = key(a.record, axis), kb = key(b.record, axis);
      return ka != kb ? ka > kb : a.record.position > b.record.position;
    }
  };
  std::priority_queue<Head, std::vector<Head>, Later> heads{Later{Axis::z}};
  std::uint64_t points = 0;
};

ExternalSort::ExternalSort(const std::string& input, std::optional<core::PointFormat> format, Axis axis,
                           const std::string& tmp_dir, std::uint64_t memory_limit_bytes,
                           const core::ProgressCallback& progress)
    : ExternalSort(
          [reader = std::shared_ptr<core::PointReader>(core::open_point_reader(input, format)), &progress,
           batch = std::make_shared<core::PointBatch>()](std::vector<core::Vec3>& out, std::size_t max) {
            reader->read(*batch, max);
            out.swap(batch->points);
            if (progress) progress({"sort", reader->bytes_read(), reader->file_size()});
            return out.size();
          },
          axis, tmp_dir, memory_limit_bytes) {
  if (state_->points == 0) throw core::InputError(input, "", "no points");
}

ExternalSort::ExternalSort(const PointSource& source, Axis axis, const std::string& tmp_dir,
                           std::uint64_t memory_limit_bytes)
    : state_(std::make_unique<State>()) {
  State& s = *state_;
  s.axis = axis;
  s.heads = decltype(s.heads)(State::Later{axis});
  const std::size_t capacity = std::max<std::uint64_t>(1024, memory_limit_bytes / (2 * sizeof(Record)));
  auto by_key = [axis](const Record& a, const Record& b) {
    const double ka = key(a, axis), kb = key(b, axis);
    return ka != kb ? ka < kb : a.position < b.position;
  };
  std::vector<Record> run;
  run.reserve(std::min<std::size_t>(capacity, 1u << 20));
  auto flush = [&] {
    std::sort(run.begin(), run.end(), by_key);
    if (s.readers.empty()) {  // --tmp-dir may name a folder still to make
      std::error_code ec;
      std::filesystem::create_directories(tmp_dir, ec);
      if (ec) throw core::OutputError(tmp_dir, "cannot create the folder for sorting: " + ec.message());
    }
    s.readers.push_back(std::make_unique<RunReader>(write_run(tmp_dir, run), tmp_dir));
    run.clear();
  };
  std::vector<core::Vec3> batch;
  while (source(batch, 1u << 16) > 0) {
    for (const core::Vec3& p : batch) {
      if (run.size() == capacity) flush();
      run.push_back({p, s.points++});
    }
  }
  if (s.readers.empty()) {
    std::sort(run.begin(), run.end(), by_key);
    s.memory_run = std::move(run);
    return;
  }
  if (!run.empty()) flush();
  for (std::size_t i = 0; i < s.readers.size(); ++i) {
    Record r;
    if (s.readers[i]->next(r)) s.heads.push({r, i});
  }
}

ExternalSort::~ExternalSort() = default;

std::size_t ExternalSort::read(std::vector<core::Vec3>& out, std::vector<std::uint32_t>& positions, std::size_t max) {
  State& s = *state_;
  out.clear();
  positions.clear();
  if (s.readers.empty()) {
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
  while (out.size() < max && !s.heads.empty()) {
    const State::Head h = s.heads.top();
    s.heads.pop();
    out.push_back(h.record.point);
    positions.push_back(static_cast<std::uint32_t>(h.record.position));
    Record r;
    if (s.readers[h.run]->next(r)) s.heads.push({r, h.run});
  }
  return out.size();
}

std::size_t ExternalSort::runs() const { return state_->readers.empty() ? 1 : state_->readers.size(); }
std::uint64_t ExternalSort::points() const { return state_->points; }

}  // namespace convect::streaming
