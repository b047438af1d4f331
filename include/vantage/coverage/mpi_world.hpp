#pragma once
/// The MPI world of a `vantage` process started by `mpirun -n K` (or with --mpi): the ranks of a
/// tiled audit (coverage/band_exchange.hpp) over MPI point-to-point messages, and the end of a
/// run on every rank, so that a failure anywhere makes every rank exit non-zero with one line
/// from rank 0 and rank 0 write nothing. Built with MPI when the library is found at configure
/// time (Debian's libopenmpi-dev); without it, start() refuses with a one-line error.
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "vantage/core/error.hpp"
#include "vantage/coverage/band_exchange.hpp"

namespace vantage::coverage {

/// Whether this vantage was built with MPI.
bool mpi_built();
/// Whether an MPI launcher started this process: OpenMPI's OMPI_COMM_WORLD_SIZE, MPICH/Hydra's
/// PMI_SIZE or PMIx's PMIX_RANK in the environment. O(1).
bool launched_by_mpi();

class MpiWorld final : public BandExchange {
 public:
  /// Initialises MPI (one thread calls it: the kernel's workers never do). Once per process.
  /// Throws vantage::Error (kUsage) when this vantage was built without MPI.
  static std::unique_ptr<MpiWorld> start(int& argc, char**& argv);
  ~MpiWorld() override;  ///< MPI_Finalize
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  int share(int value) override;
  bool stop_requested() override;
  void send(int band, const std::vector<std::byte>& payload) override;
  std::vector<std::byte> receive(int band, int from) override;

  /// Rank 0, after its last band and before it writes anything: waits for every other rank's
  /// outcome and throws the first failed rank's error ("rank K: …", with its category).
  void gather_outcomes();
  /// The end of the run, on every rank, with this rank's exit code (0 = success) and error line.
  /// A worker sends its outcome to rank 0 and waits for the verdict; rank 0 asks the workers to
  /// stop when it failed, collects every outcome and sends the verdict. Returns the exit code
  /// of this process: rank 0's own code, else the first failed rank's (so 0 only when all
  /// ranks succeeded). On rank 0, `failed_message` gets the failed worker's line when rank 0 itself
  /// succeeded but a worker did not (to print it).
  int finish(int code, const std::string& message, std::string* failed_message = nullptr);

 private:
  MpiWorld(int rank, int size);
  struct Outcome {
    bool done = false;
    int code = 0;
    int category = 0;
    std::string message;
  };
  void receive_outcome(int from, const std::vector<std::byte>& bytes);
  [[noreturn]] void throw_outcome(int from) const;
  void discard_band(int from);
  int rank_ = 0, size_ = 1;
  bool stop_ = false;
  std::vector<Outcome> outcomes_;  // rank 0: per rank
};

}  // namespace vantage::coverage
