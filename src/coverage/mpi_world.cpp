#include "vantage/coverage/mpi_world.hpp"

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>

#ifdef VANTAGE_HAVE_MPI
// The C interface only: the C++ bindings are deprecated and do not compile warning-free.
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace vantage::coverage {

bool mpi_built() {
#ifdef VANTAGE_HAVE_MPI
  return true;
#else
  return false;
#endif
}

bool launched_by_mpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK"})
    if (std::getenv(v)) return true;
  return false;
}

MpiWorld::MpiWorld(int rank, int size) : rank_(rank), size_(size), outcomes_(static_cast<std::size_t>(size)) {}

namespace {
// An error as a worker reports it and rank 0 rethrows it: the exit code says the category.
Error outcome_error(int code, const std::string& message) {
  return Error(code == 1 ? ErrorCategory::kUsage : ErrorCategory::kInput, message);
}
}  // namespace

void MpiWorld::throw_outcome(int from) const {
  const Outcome& o = outcomes_[static_cast<std::size_t>(from)];
  if (o.code != 0) throw outcome_error(o.code, "rank " + std::to_string(from) + ": " + o.message);
  throw Error(ErrorCategory::kInternal, "rank " + std::to_string(from) + " ended before it sent all its tiles");
}

void MpiWorld::receive_outcome(int from, const std::vector<std::byte>& bytes) {
  Outcome& o = outcomes_[static_cast<std::size_t>(from)];
  o.done = true;
  std::int32_t code = 2;
  if (bytes.size() >= sizeof code) std::memcpy(&code, bytes.data(), sizeof code);
  o.code = code;
  if (bytes.size() > sizeof code)
    o.message.assign(reinterpret_cast<const char*>(bytes.data()) + sizeof code, bytes.size() - sizeof code);
}

#ifdef VANTAGE_HAVE_MPI

namespace {
// Message tags. A worker sends its bands (a header, then the bytes in chunks) and at the end its
// outcome; rank 0 sends control messages (stop, then the verdict). Messages from one sender
// arrive in order, so rank 0 reads a worker's bands and outcome in the order they were sent.
constexpr int kTagBand = 11, kTagChunk = 12, kTagOutcome = 13, kTagControl = 14, kTagShare = 15;
constexpr std::size_t kChunkBytes = std::size_t{1} << 30;  // MPI counts are ints
struct BandHeader {
  std::int64_t band = 0;
  std::uint64_t bytes = 0;
};
struct Control {
  std::int32_t kind = 0;  // 1 = stop, 2 = verdict
  std::int32_t code = 0;
};

std::vector<std::byte> receive_bytes(int from, int tag) {
  MPI_Status st;
  MPI_Probe(from, tag, MPI_COMM_WORLD, &st);
  int n = 0;
  MPI_Get_count(&st, MPI_BYTE, &n);
  std::vector<std::byte> b(static_cast<std::size_t>(std::max(n, 0)));
  MPI_Recv(b.data(), n, MPI_BYTE, from, tag, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return b;
}

int probe_tag(int from) {
  MPI_Status st;
  MPI_Probe(from, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
  return st.MPI_TAG;
}

void receive_chunks(int from, std::byte* data, std::uint64_t bytes) {
  for (std::uint64_t at = 0; at < bytes; at += kChunkBytes) {
    const int n = static_cast<int>(std::min<std::uint64_t>(kChunkBytes, bytes - at));
    MPI_Recv(data + at, n, MPI_BYTE, from, kTagChunk, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
}
}  // namespace

std::unique_ptr<MpiWorld> MpiWorld::start(int& argc, char**& argv) {
  int provided = 0;
  // The kernel's worker threads never call MPI: only the thread that started it does.
  MPI_Init_thread(&argc, &argv, MPI_THREAD_FUNNELED, &provided);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return std::unique_ptr<MpiWorld>(new MpiWorld(rank, size));
}

MpiWorld::~MpiWorld() { MPI_Finalize(); }

int MpiWorld::share(int value) {
  std::int32_t v = value;
  if (rank_ == 0) {
    for (int r = 1; r < size_; ++r) MPI_Send(&v, 1, MPI_INT32_T, r, kTagShare, MPI_COMM_WORLD);
    return value;
  }
  // Rank 0 sends the value or, when it failed first, asks to stop.
  MPI_Status st;
  MPI_Probe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &st);
  if (st.MPI_TAG != kTagShare) {
    stop_ = true;
    throw Error(ErrorCategory::kInternal, "stopped: rank 0 failed");
  }
  MPI_Recv(&v, 1, MPI_INT32_T, 0, kTagShare, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return v;
}

bool MpiWorld::stop_requested() {
  if (stop_) return true;
  int flag = 0;
  MPI_Iprobe(0, kTagControl, MPI_COMM_WORLD, &flag, MPI_STATUS_IGNORE);
  // A control message before the outcome is always "stop": the verdict comes after it. It is
  // read in finish().
  stop_ = flag != 0;
  return stop_;
}

void MpiWorld::send(int band, const std::vector<std::byte>& payload) {
  const BandHeader h{band, payload.size()};
  MPI_Send(&h, sizeof h, MPI_BYTE, 0, kTagBand, MPI_COMM_WORLD);
  for (std::size_t at = 0; at < payload.size(); at += kChunkBytes) {
    const int n = static_cast<int>(std::min(kChunkBytes, payload.size() - at));
    MPI_Send(payload.data() + at, n, MPI_BYTE, 0, kTagChunk, MPI_COMM_WORLD);
  }
}

std::vector<std::byte> MpiWorld::receive(int band, int from) {
  if (outcomes_[static_cast<std::size_t>(from)].done) throw_outcome(from);
  if (probe_tag(from) == kTagOutcome) {
    receive_outcome(from, receive_bytes(from, kTagOutcome));
    throw_outcome(from);
  }
  BandHeader h;
  MPI_Recv(&h, sizeof h, MPI_BYTE, from, kTagBand, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  if (h.band != band)
    throw Error(ErrorCategory::kInternal, "rank " + std::to_string(from) + " sent tile " + std::to_string(h.band) + " for tile " +
                                              std::to_string(band) + ": do all ranks run the same command on the same files?");
  std::vector<std::byte> b(h.bytes);
  receive_chunks(from, b.data(), h.bytes);
  return b;
}

void MpiWorld::discard_band(int from) {
  BandHeader h;
  MPI_Recv(&h, sizeof h, MPI_BYTE, from, kTagBand, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  std::vector<std::byte> b(std::min<std::uint64_t>(h.bytes, kChunkBytes));
  for (std::uint64_t at = 0; at < h.bytes; at += kChunkBytes) {
    const int n = static_cast<int>(std::min<std::uint64_t>(kChunkBytes, h.bytes - at));
    MPI_Recv(b.data(), n, MPI_BYTE, from, kTagChunk, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  }
}

void MpiWorld::gather_outcomes() {
  for (int r = 1; r < size_; ++r) {
    if (outcomes_[static_cast<std::size_t>(r)].done) continue;
    if (probe_tag(r) != kTagOutcome)
      throw Error(ErrorCategory::kInternal, "rank " + std::to_string(r) + " sent more tiles than it was given");
    receive_outcome(r, receive_bytes(r, kTagOutcome));
  }
  for (int r = 1; r < size_; ++r)
    if (outcomes_[static_cast<std::size_t>(r)].code != 0) throw_outcome(r);
}

int MpiWorld::finish(int code, const std::string& message, std::string* failed_message) {
  if (rank_ != 0) {
    std::vector<std::byte> out(sizeof(std::int32_t) + message.size());
    const std::int32_t c = code;
    std::memcpy(out.data(), &c, sizeof c);
    std::memcpy(out.data() + sizeof c, message.data(), message.size());
    MPI_Send(out.data(), static_cast<int>(out.size()), MPI_BYTE, 0, kTagOutcome, MPI_COMM_WORLD);
    // Rank 0's messages until the verdict: stop requests, and a shared value this rank failed before reading.
    Control ctl;
    while (ctl.kind != 2) {
      if (probe_tag(0) == kTagShare) {
        std::int32_t v = 0;
        MPI_Recv(&v, 1, MPI_INT32_T, 0, kTagShare, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        continue;
      }
      MPI_Recv(&ctl, sizeof ctl, MPI_BYTE, 0, kTagControl, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    }
    return ctl.code;
  }
  // Rank 0: a failure here stops the workers early; then every outcome is read (their bands
  // still in flight are read and dropped) and the verdict sent.
  std::vector<MPI_Request> stops;
  std::vector<Control> stop_msgs(static_cast<std::size_t>(size_), Control{1, 0});
  if (code != 0)
    for (int r = 1; r < size_; ++r)
      if (!outcomes_[static_cast<std::size_t>(r)].done) {
        stops.emplace_back();
        MPI_Isend(&stop_msgs[static_cast<std::size_t>(r)], sizeof(Control), MPI_BYTE, r, kTagControl, MPI_COMM_WORLD,
                  &stops.back());
      }
  for (int r = 1; r < size_; ++r) {
    while (!outcomes_[static_cast<std::size_t>(r)].done) {
      if (probe_tag(r) == kTagOutcome) receive_outcome(r, receive_bytes(r, kTagOutcome));
      else discard_band(r);
    }
  }
  int verdict = code;
  for (int r = 1; r < size_ && verdict == 0; ++r)
    if (const Outcome& o = outcomes_[static_cast<std::size_t>(r)]; o.code != 0) {
      verdict = o.code;
      if (failed_message) *failed_message = "rank " + std::to_string(r) + ": " + o.message;
    }
  const Control v{2, verdict};
  for (int r = 1; r < size_; ++r) MPI_Send(&v, sizeof v, MPI_BYTE, r, kTagControl, MPI_COMM_WORLD);
  if (!stops.empty()) MPI_Waitall(static_cast<int>(stops.size()), stops.data(), MPI_STATUSES_IGNORE);
  return verdict;
}

#else  // built without MPI

std::unique_ptr<MpiWorld> MpiWorld::start(int&, char**&) {
  throw Error(ErrorCategory::kUsage,
              "this vantage was built without MPI: install libopenmpi-dev and openmpi-bin (make does) and rebuild, "
              "or run it without mpirun");
}
MpiWorld::~MpiWorld() = default;
int MpiWorld::share(int value) { return value; }
bool MpiWorld::stop_requested() { return false; }
void MpiWorld::send(int, const std::vector<std::byte>&) {}
std::vector<std::byte> MpiWorld::receive(int, int from) { throw_outcome(from); }
void MpiWorld::gather_outcomes() {}
int MpiWorld::finish(int code, const std::string&, std::string*) { return code; }

#endif

}  // namespace vantage::coverage
