// Comm on MPI (src/parallel/comm.hpp). Compiled into every build; the MPI calls only with
// DEM_ENABLE_MPI (CMake defines DEM_HAVE_MPI), else launchedComm() always says "no MPI".
#include "parallel/comm.hpp"

#include <algorithm>
#include <cstdlib>
#include <stdexcept>

#ifdef DEM_HAVE_MPI
// The C interface only (the deprecated C++ bindings need libmpi_cxx).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#endif

namespace dem {

void SingleProcess::abort(int code) const { std::exit(code); }

#ifdef DEM_HAVE_MPI
namespace {

void check(int rc, const char* what) {
  if (rc != MPI_SUCCESS) {
    char msg[MPI_MAX_ERROR_STRING];
    int len = 0;
    MPI_Error_string(rc, msg, &len);
    throw std::runtime_error(std::string("MPI: ") + what + " failed: " + std::string(msg, size_t(len)));
  }
}

class MpiComm final : public Comm {
 public:
  MpiComm() {
    check(MPI_Comm_rank(MPI_COMM_WORLD, &rank_), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &size_), "MPI_Comm_size");
  }
  ~MpiComm() override {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (!finalized) MPI_Finalize();
  }
  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::uint32_t anyOf(std::uint32_t flags) const override {
    std::uint32_t out = 0;
    check(MPI_Allreduce(&flags, &out, 1, MPI_UINT32_T, MPI_BOR, MPI_COMM_WORLD), "MPI_Allreduce(BOR)");
    return out;
  }
  long long sum(long long v) const override {
    long long out = 0;
    check(MPI_Allreduce(&v, &out, 1, MPI_LONG_LONG, MPI_SUM, MPI_COMM_WORLD), "MPI_Allreduce(SUM)");
    return out;
  }
  std::vector<Bytes> exchange(const std::vector<Bytes>& send) const override {
    if (int(send.size()) != size_) throw std::logic_error("Comm::exchange: one buffer per rank");
    std::vector<long long> scount(static_cast<size_t>(size_)), rcount(static_cast<size_t>(size_));
    for (int r = 0; r < size_; ++r) scount[size_t(r)] = (long long)send[size_t(r)].size();
    check(MPI_Alltoall(scount.data(), 1, MPI_LONG_LONG, rcount.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD),
          "MPI_Alltoall");
    std::vector<Bytes> recv(static_cast<size_t>(size_));
    std::vector<MPI_Request> req;
    req.reserve(size_t(2 * size_));
    for (int r = 0; r < size_; ++r) {
      recv[size_t(r)].resize(size_t(rcount[size_t(r)]));
      if (rcount[size_t(r)] > 0) post(MPI_Irecv, recv[size_t(r)].data(), rcount[size_t(r)], r, req);
    }
    for (int r = 0; r < size_; ++r)
      if (scount[size_t(r)] > 0)
        post(MPI_Isend, const_cast<std::uint8_t*>(send[size_t(r)].data()), scount[size_t(r)], r, req);
    check(MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
    return recv;
  }
  std::vector<Bytes> allGather(const Bytes& mine) const override {
    long long n = (long long)mine.size();
    std::vector<long long> counts(static_cast<size_t>(size_));
    check(MPI_Allgather(&n, 1, MPI_LONG_LONG, counts.data(), 1, MPI_LONG_LONG, MPI_COMM_WORLD), "MPI_Allgather");
    std::vector<Bytes> out(static_cast<size_t>(size_));
    std::vector<MPI_Request> req;
    for (int r = 0; r < size_; ++r) {
      out[size_t(r)].resize(size_t(counts[size_t(r)]));
      if (counts[size_t(r)] > 0) post(MPI_Irecv, out[size_t(r)].data(), counts[size_t(r)], r, req);
    }
    for (int r = 0; r < size_; ++r)
      if (n > 0) post(MPI_Isend, const_cast<std::uint8_t*>(mine.data()), n, r, req);
    check(MPI_Waitall(int(req.size()), req.data(), MPI_STATUSES_IGNORE), "MPI_Waitall");
    return out;
  }
  [[noreturn]] void abort(int code) const override {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::exit(code);
  }
  std::string describe() const override {
    char lib[MPI_MAX_LIBRARY_VERSION_STRING];
    int len = 0;
    MPI_Get_library_version(lib, &len);
    std::string v(lib, size_t(len));
    v = v.substr(0, v.find_first_of(",\n"));
    return "MPI (" + v + "), " + std::to_string(size_) + (size_ == 1 ? " rank" : " ranks");
  }

 private:
  // Messages larger than INT_MAX bytes are sent in pieces of at most 1 GiB (same tag, in order).
  template <class Fn>
  static void post(Fn fn, std::uint8_t* data, long long count, int peer, std::vector<MPI_Request>& req) {
    const long long chunk = 1LL << 30;
    for (long long off = 0; off < count; off += chunk) {
      req.emplace_back();
      check(fn(data + off, int(std::min(chunk, count - off)), MPI_BYTE, peer, 0, MPI_COMM_WORLD, &req.back()),
            "MPI point-to-point");
    }
  }
  int rank_ = 0, size_ = 1;
};

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_RANK", "PMI_SIZE", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace

std::unique_ptr<Comm> launchedComm(int* argc, char*** argv) {
  if (!launchedByMpi()) return nullptr;
  check(MPI_Init(argc, argv), "MPI_Init");
  return std::make_unique<MpiComm>();
}
bool mpiCompiled() { return true; }
#else
std::unique_ptr<Comm> launchedComm(int*, char***) { return nullptr; }
bool mpiCompiled() { return false; }
#endif

}  // namespace dem
