// SPDX-License-Identifier: MIT
/// The MPI_Comm behind a Communicator, for code that hands it to an MPI library: parallel HDF5's
/// MPI-IO driver in io/. The communicator itself keeps MPI out of its header; this one includes
/// mpi.h, so only translation units of targets that link MPI include it. A typed handle, not a cast
/// through void*: an MPI_Comm is a pointer in Open MPI and an int in MPICH, so the code builds
/// against either.
#pragma once

#include <mpi.h>

#include "communicator.hpp"

namespace phistar::decomposition {

struct Communicator::Handle {
  MPI_Comm comm = MPI_COMM_NULL;
  bool owned =
      false;  ///< a split, freed with the last copy of its Communicator (if MPI is still up)
  Handle(MPI_Comm c, bool own) : comm(c), owned(own) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  ~Handle();
};

inline MPI_Comm native(const Communicator& c) { return c.handle().comm; }

}  // namespace phistar::decomposition
