// The communication a decomposed run needs (issue 16), behind an interface small enough that a
// later port to Cabana's halo and migration layer, or to another transport, replaces one file:
// src/parallel/mpi_comm.cpp implements it on MPI, SingleProcess here is the one-rank case (no MPI
// at all). Host only: buffers are bytes the caller packed, so nothing here knows a particle.
// Every call is collective: every rank of the run calls it, in the same order.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace dem {

using Bytes = std::vector<std::uint8_t>;

class Comm {
 public:
  virtual ~Comm() = default;
  virtual int rank() const = 0;
  virtual int size() const = 0;
  /// Bitwise OR of every rank's flags (decisions all ranks must share: rebuild, stop, guards).
  virtual std::uint32_t anyOf(std::uint32_t flags) const = 0;
  /// Sum of every rank's count (exact: integers).
  virtual long long sum(long long v) const = 0;
  /// recv[r] = what rank r put in its send[this rank]; send has size() entries (empty: nothing).
  virtual std::vector<Bytes> exchange(const std::vector<Bytes>& send) const = 0;
  /// every rank's `mine`, in rank order, on every rank.
  virtual std::vector<Bytes> allGather(const Bytes& mine) const = 0;
  /// Stop every rank of the run now with exit status `code` (an error on one rank must not leave
  /// the others waiting in a collective call).
  [[noreturn]] virtual void abort(int code) const = 0;
  /// "MPI (Open MPI 4.1.4), 3 ranks" or "one process".
  virtual std::string describe() const = 0;
};

/// One rank, no transport: what a run without mpirun uses, and what tests of the decomposition
/// logic use in one process.
class SingleProcess final : public Comm {
 public:
  int rank() const override { return 0; }
  int size() const override { return 1; }
  std::uint32_t anyOf(std::uint32_t flags) const override { return flags; }
  long long sum(long long v) const override { return v; }
  std::vector<Bytes> exchange(const std::vector<Bytes>& send) const override { return send; }
  std::vector<Bytes> allGather(const Bytes& mine) const override { return {mine}; }
  [[noreturn]] void abort(int code) const override;
  std::string describe() const override { return "one process"; }
};

/// The run's communicator: MPI when this build has it (DEM_ENABLE_MPI) and the process was started
/// by an MPI launcher (mpirun, srun: MPI is then initialised here), else nullptr. The returned
/// object finalises MPI when destroyed.
std::unique_ptr<Comm> launchedComm(int* argc, char*** argv);

/// Whether this build can run on several ranks.
bool mpiCompiled();

}  // namespace dem
