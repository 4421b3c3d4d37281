// SPDX-License-Identifier: MIT
#include "communicator.hpp"

#include <mpi.h>

#include "mpi_handle.hpp"

#include <climits>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace phistar::decomposition {

namespace {
int as_count(std::size_t n) {
  if (n > static_cast<std::size_t>(INT_MAX)) throw std::length_error("MPI message above 2 GiB");
  return static_cast<int>(n);
}

template <typename T>
void broadcast_vector(std::vector<T>& v, MPI_Datatype type, int width, int root, MPI_Comm comm) {
  std::uint64_t n = v.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, comm);
  v.resize(n);
  if (n > 0) MPI_Bcast(v.data(), as_count(n * static_cast<std::uint64_t>(width)), type, root, comm);
}

/// Offsets (size + 1) → MPI's int counts and displacements.
void counts_of(const std::vector<std::size_t>& offset, std::vector<int>& count,
               std::vector<int>& displ) {
  const std::size_t ranks = offset.size() - 1;
  count.resize(ranks), displ.resize(ranks);
  for (std::size_t r = 0; r < ranks; ++r)
    count[r] = as_count(offset[r + 1] - offset[r]), displ[r] = as_count(offset[r]);
}

void sum_fixed(void* in, void* inout, int* len, MPI_Datatype*) {
  for (int k = 0; k < *len; ++k) {
    engine::dem::FixedPoint a, b;
    std::memcpy(&a, static_cast<char*>(in) + 16 * k, 16);
    std::memcpy(&b, static_cast<char*>(inout) + 16 * k, 16);
    b += a;
    std::memcpy(static_cast<char*>(inout) + 16 * k, &b, 16);
  }
}
}  // namespace

void set_transport_defaults() {
  setenv("OMPI_MCA_btl_vader_eager_limit", "32768", 0);  // 0: keep a value already set
  // MPI-IO by ROMIO, not OMPIO: OMPIO's shared-file-pointer component opens a named semaphore per
  // file *name* (/dev/shm/sem.OMPIO_final.h5.tmp): one process that dies inside that open leaves
  // every later open of the name on the node waiting for ever, and its write errors go to stderr.
  setenv("OMPI_MCA_io", "^ompio", 0);
}

MpiSession::MpiSession(int* argc, char*** argv) {
  set_transport_defaults();
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw std::runtime_error("MPI_Init_thread failed");
}

MpiSession::~MpiSession() { MPI_Finalize(); }

Communicator::Handle::~Handle() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (owned && !finalized) MPI_Comm_free(&comm);
}

Communicator Communicator::world() {
  static const auto handle = std::make_shared<const Handle>(MPI_COMM_WORLD, false);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return Communicator(handle, rank, size);
}

Communicator Communicator::self() {
  static const auto handle = std::make_shared<const Handle>(MPI_COMM_SELF, false);
  return Communicator(handle, 0, 1);
}

Communicator Communicator::split(int colour) const {
  MPI_Comm out;
  MPI_Comm_split(handle_->comm, colour, rank_, &out);
  int rank = 0, size = 1;
  MPI_Comm_rank(out, &rank);
  MPI_Comm_size(out, &size);
  return Communicator(std::make_shared<const Handle>(out, true), rank, size);
}

Communicator Communicator::node() const {
  MPI_Comm out;
  MPI_Comm_split_type(handle_->comm, MPI_COMM_TYPE_SHARED, rank_, MPI_INFO_NULL, &out);
  int rank = 0, size = 1;
  MPI_Comm_rank(out, &rank);
  MPI_Comm_size(out, &size);
  return Communicator(std::make_shared<const Handle>(out, true), rank, size);
}

void Communicator::barrier() const { MPI_Barrier(handle_->comm); }

void Communicator::abort(int code) const {
  MPI_Abort(handle_->comm, code);
  std::abort();  // MPI_Abort does not return; this tells the compiler so
}

void Communicator::broadcast(std::string& text, int root) const {
  std::vector<char> bytes(text.begin(), text.end());
  broadcast_vector(bytes, MPI_CHAR, 1, root, handle_->comm);
  text.assign(bytes.begin(), bytes.end());
}

void Communicator::broadcast(engine::HardSphereState& s, int root) const {
  const MPI_Comm c = handle_->comm;
  MPI_Bcast(&s.box, 1, MPI_DOUBLE, root, c);
  broadcast_vector(s.position, MPI_DOUBLE, 3, root, c);
  broadcast_vector(s.velocity, MPI_DOUBLE, 3, root, c);
  broadcast_vector(s.diameter, MPI_DOUBLE, 1, root, c);
  broadcast_vector(s.species, MPI_INT32_T, 1, root, c);
  broadcast_vector(s.id, MPI_INT64_T, 1, root, c);
}

void Communicator::broadcast(std::span<double> values, int root) const {
  MPI_Bcast(values.data(), as_count(values.size()), MPI_DOUBLE, root, handle_->comm);
}

void Communicator::broadcast(std::span<std::int32_t> values, int root) const {
  MPI_Bcast(values.data(), as_count(values.size()), MPI_INT32_T, root, handle_->comm);
}

std::int64_t Communicator::sum(std::int64_t value) const {
  std::int64_t out = 0;
  MPI_Allreduce(&value, &out, 1, MPI_INT64_T, MPI_SUM, handle_->comm);
  return out;
}

void Communicator::sum(std::span<std::int64_t> values) const {
  MPI_Allreduce(MPI_IN_PLACE, values.data(), as_count(values.size()), MPI_INT64_T, MPI_SUM,
                handle_->comm);
}

void Communicator::sum(std::span<engine::dem::FixedPoint> values) const {
  if (size_ == 1 || values.empty()) return;
  static_assert(sizeof(engine::dem::FixedPoint) == 16);
  // MPI has no 128-bit integer: a 16-byte contiguous type and a commutative user operation (integer
  // addition is associative, so the reduction tree cannot change the result).
  static MPI_Datatype type = [] {
    MPI_Datatype t;
    MPI_Type_contiguous(16, MPI_BYTE, &t);
    MPI_Type_commit(&t);
    return t;
  }();
  static MPI_Op op = [] {
    MPI_Op o;
    MPI_Op_create(&sum_fixed, 1, &o);
    return o;
  }();
  std::vector<engine::dem::FixedPoint> out(values.size());
  MPI_Allreduce(values.data(), out.data(), as_count(values.size()), type, op, handle_->comm);
  std::copy(out.begin(), out.end(), values.begin());
}

double Communicator::max(double value) const {
  double out = value;
  MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MAX, handle_->comm);
  return out;
}

double Communicator::min(double value) const {
  double out = value;
  MPI_Allreduce(&value, &out, 1, MPI_DOUBLE, MPI_MIN, handle_->comm);
  return out;
}

bool Communicator::any(bool value) const {
  int v = value ? 1 : 0, out = 0;
  MPI_Allreduce(&v, &out, 1, MPI_INT, MPI_LOR, handle_->comm);
  return out != 0;
}

std::vector<std::byte> Communicator::exchange(const std::vector<std::byte>& send,
                                              const std::vector<std::size_t>& send_offset,
                                              std::vector<std::size_t>& recv_offset) const {
  std::vector<int> scount, sdispl, rcount(size_), rdispl(size_);
  counts_of(send_offset, scount, sdispl);
  MPI_Alltoall(scount.data(), 1, MPI_INT, rcount.data(), 1, MPI_INT, handle_->comm);
  recv_offset.assign(size_ + 1, 0);
  for (int r = 0; r < size_; ++r)
    recv_offset[r + 1] = recv_offset[r] + static_cast<std::size_t>(rcount[r]);
  std::vector<std::byte> recv(recv_offset.back());
  exchange(send, send_offset, recv, recv_offset);
  return recv;
}

void Communicator::exchange(const std::vector<std::byte>& send,
                            const std::vector<std::size_t>& send_offset,
                            std::vector<std::byte>& recv,
                            const std::vector<std::size_t>& recv_offset) const {
  std::vector<int> scount, sdispl, rcount, rdispl;
  counts_of(send_offset, scount, sdispl);
  counts_of(recv_offset, rcount, rdispl);
  MPI_Alltoallv(send.data(), scount.data(), sdispl.data(), MPI_BYTE, recv.data(), rcount.data(),
                rdispl.data(), MPI_BYTE, handle_->comm);
}

struct PendingExchange::Requests {
  std::vector<MPI_Request> list;
};

PendingExchange::Requests& PendingExchange::requests() {
  if (!requests_) requests_ = std::make_unique<Requests>();  // (a moved-from object has none)
  return *requests_;
}

PendingExchange::PendingExchange() : requests_(std::make_unique<Requests>()) {}
PendingExchange::PendingExchange(PendingExchange&&) noexcept = default;
PendingExchange& PendingExchange::operator=(PendingExchange&& other) noexcept {
  if (this != &other) finish(), requests_ = std::move(other.requests_);
  return *this;
}
PendingExchange::~PendingExchange() {
  int finalized = 0;
  MPI_Finalized(&finalized);
  if (!finalized)
    finish();  // (after MPI_Finalize, e.g. while an exception unwinds, there is nothing to wait
               // for)
}

void PendingExchange::finish() {
  if (!requests_ || requests_->list.empty()) return;
  MPI_Waitall(as_count(requests_->list.size()), requests_->list.data(), MPI_STATUSES_IGNORE);
  requests_->list.clear();
}

bool PendingExchange::test() {
  if (!requests_ || requests_->list.empty()) return true;
  int done = 0;
  MPI_Testall(as_count(requests_->list.size()), requests_->list.data(), &done, MPI_STATUSES_IGNORE);
  if (done) requests_->list.clear();
  return done != 0;
}

void Communicator::start_exchange(std::span<const std::byte> send,
                                  const std::vector<std::size_t>& send_offset,
                                  std::span<std::byte> recv,
                                  const std::vector<std::size_t>& recv_offset,
                                  PendingExchange& pending) const {
  std::vector<MPI_Request>& list = pending.requests().list;
  constexpr int kTag =
      0x5048;  // the messages between two ranks are matched in the order they were started
  const MPI_Comm c = handle_->comm;
  // Receives first, so that a message finds its buffer posted.
  for (int r = 0; r < size_; ++r)
    if (const std::size_t n = recv_offset[r + 1] - recv_offset[r]; n > 0) {
      list.emplace_back();
      MPI_Irecv(recv.data() + recv_offset[r], as_count(n), MPI_BYTE, r, kTag, c, &list.back());
    }
  for (int r = 0; r < size_; ++r)
    if (const std::size_t n = send_offset[r + 1] - send_offset[r]; n > 0) {
      list.emplace_back();
      // (MPI-3 takes a const buffer; Open MPI 4 and MPICH declare it so.)
      MPI_Isend(send.data() + send_offset[r], as_count(n), MPI_BYTE, r, kTag, c, &list.back());
    }
}

void Communicator::start_any(const int& in, int& out, PendingExchange& pending) const {
  std::vector<MPI_Request>& list = pending.requests().list;
  list.emplace_back();
  MPI_Iallreduce(&in, &out, 1, MPI_INT, MPI_LOR, handle_->comm, &list.back());
}

std::vector<double> Communicator::allgather(const std::vector<double>& mine) const {
  int n = as_count(mine.size());
  std::vector<int> counts(size_), displ(size_);
  MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, handle_->comm);
  std::size_t total = 0;
  for (int r = 0; r < size_; ++r)
    displ[r] = as_count(total), total += static_cast<std::size_t>(counts[r]);
  std::vector<double> out(total);
  MPI_Allgatherv(mine.data(), n, MPI_DOUBLE, out.data(), counts.data(), displ.data(), MPI_DOUBLE,
                 handle_->comm);
  return out;
}

std::vector<std::byte> Communicator::gather(const std::vector<std::byte>& mine, int root) const {
  int n = as_count(mine.size());
  std::vector<int> counts(size_), displ(size_);
  MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, root, handle_->comm);
  std::size_t total = 0;
  if (rank_ == root)
    for (int r = 0; r < size_; ++r)
      displ[r] = as_count(total), total += static_cast<std::size_t>(counts[r]);
  std::vector<std::byte> out(total);
  MPI_Gatherv(mine.data(), n, MPI_BYTE, out.data(), counts.data(), displ.data(), MPI_BYTE, root,
              handle_->comm);
  return out;
}

}  // namespace phistar::decomposition
