// SPDX-License-Identifier: MIT
#include "communicator.hpp"

#include <mpi.h>

#include <stdexcept>

namespace phistar::decomposition {

namespace {
MPI_Comm as_comm(void* c) { return reinterpret_cast<MPI_Comm>(c); }

template <typename T>
void broadcast_vector(std::vector<T>& v, MPI_Datatype type, int width, int root, MPI_Comm comm) {
  std::uint64_t n = v.size();
  MPI_Bcast(&n, 1, MPI_UINT64_T, root, comm);
  v.resize(n);
  if (n > 0) MPI_Bcast(v.data(), static_cast<int>(n) * width, type, root, comm);
}
}  // namespace

MpiSession::MpiSession(int* argc, char*** argv) {
  int provided = 0;
  if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
    throw std::runtime_error("MPI_Init_thread failed");
}

MpiSession::~MpiSession() { MPI_Finalize(); }

Communicator Communicator::world() {
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  return Communicator(reinterpret_cast<void*>(MPI_COMM_WORLD), rank, size);
}

void Communicator::barrier() const { MPI_Barrier(as_comm(comm_)); }

void Communicator::broadcast(std::string& text, int root) const {
  std::vector<char> bytes(text.begin(), text.end());
  broadcast_vector(bytes, MPI_CHAR, 1, root, as_comm(comm_));
  text.assign(bytes.begin(), bytes.end());
}

void Communicator::broadcast(engine::HardSphereState& s, int root) const {
  const MPI_Comm c = as_comm(comm_);
  MPI_Bcast(&s.box, 1, MPI_DOUBLE, root, c);
  broadcast_vector(s.position, MPI_DOUBLE, 3, root, c);
  broadcast_vector(s.velocity, MPI_DOUBLE, 3, root, c);
  broadcast_vector(s.diameter, MPI_DOUBLE, 1, root, c);
  broadcast_vector(s.species, MPI_INT32_T, 1, root, c);
  broadcast_vector(s.id, MPI_INT64_T, 1, root, c);
}

std::int64_t Communicator::sum(std::int64_t value) const {
  std::int64_t out = 0;
  MPI_Allreduce(&value, &out, 1, MPI_INT64_T, MPI_SUM, as_comm(comm_));
  return out;
}

}  // namespace phistar::decomposition
