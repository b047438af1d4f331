#pragma once
/// The bands of a tiled audit shared among the processes of a group (MPI ranks): band t is traced
/// by rank t mod size; the other ranks send their bands' targets and results to rank 0, which
/// reduces and writes every band in raster order exactly as a one-process run does. Rank 0's
/// files are therefore the one-process files, bit for bit, on any number of ranks.
#include <cstddef>
#include <vector>

#include "vantage/coverage/result.hpp"
#include "vantage/coverage/target.hpp"

namespace vantage::coverage {

/// How the ranks of a tiled audit talk (coverage/mpi_exchange.hpp for MPI; tests use threads).
class BandExchange {
 public:
  virtual ~BandExchange() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// The rank that traces band `band`: round robin, so that every rank gets bands from the
  /// whole area (a dense corner of cameras is shared) and rank 0 receives them in order.
  int owner(int band) const { return band % size(); }
  /// Rank 0's `value` on every rank (rank 0 sends it, the others wait for it): the tile height,
  /// which rank 0 chooses from its memory, so that all ranks cut the raster the same way.
  /// Throws vantage::Error on a worker when rank 0 failed instead.
  virtual int share(int value) = 0;
  /// On a rank other than 0: whether rank 0 asked every rank to stop (it failed). Cheap.
  virtual bool stop_requested() = 0;
  /// On a rank other than 0: sends band `band`'s encode_band() bytes to rank 0. Blocks until
  /// rank 0 takes them (one band in flight per rank bounds the memory).
  virtual void send(int band, const std::vector<std::byte>& payload) = 0;
  /// On rank 0: band `band`'s bytes from its owner. Throws vantage::Error with the owner's own
  /// error ("rank K: …") when the owner failed instead.
  virtual std::vector<std::byte> receive(int band, int from) = 0;
};

/// A band's target and result as bytes (raster fields only: a tiled audit's bands are raster
/// bands). O(samples); about 70 bytes per sample.
std::vector<std::byte> encode_band(const Target& band, const CoverageResult& result);
/// The inverse of encode_band. Throws vantage::Error (kInternal) on bytes that are not a whole band.
void decode_band(const std::vector<std::byte>& bytes, Target& band, CoverageResult& result);

}  // namespace vantage::coverage
