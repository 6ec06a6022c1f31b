// A build without MPI (GANGLION_WITH_MPI off): every program is a process of its own.
#include "runtime/mpi/mpi_session.h"

#include <utility>

namespace ganglion::mpi {

struct Session::Streams {};

Session::Session(int& /*argc*/, char**& /*argv*/, std::string program) : program_(std::move(program)) {}
Session::~Session() = default;
int Session::finish(int code) { return code; }
std::vector<std::string> Session::gather_to_root(std::string_view bytes) { return {std::string(bytes)}; }
void Session::barrier() {}

}  // namespace ganglion::mpi
