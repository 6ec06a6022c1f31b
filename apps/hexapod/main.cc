// ganglion-hexapod: learn, walk, replay and sweep the paper's spiking CPG (docs/hexapod.md). Under mpirun or
// srun a sweep shares its runs among the ranks (docs/scaling.md); the other commands are refused there.
#include <string>
#include <vector>

#include "apps/hexapod/hexapod_cli.h"
#include "runtime/mpi/mpi_session.h"

namespace {

// The sweep's view of the MPI job. written() is the job's last collective: after it no rank waits for
// another, so a rank's exit status (a stop that another rank received, reported by rank 0) need not end
// the job.
class SessionRanks final : public ganglion::apps::hexapod::SweepRanks {
 public:
  explicit SessionRanks(ganglion::mpi::Session& session) : session_(session) {}
  int rank() const override { return session_.rank(); }
  int ranks() const override { return session_.ranks(); }
  std::vector<std::string> gather_to_root(const std::string& bytes) override {
    return session_.gather_to_root(bytes);
  }
  void written() override {
    session_.barrier();
    session_.collectives_done();
  }

 private:
  ganglion::mpi::Session& session_;
};

}  // namespace

int main(int argc, char** argv) {
  ganglion::mpi::Session mpi(argc, argv, "ganglion-hexapod");
  SessionRanks ranks(mpi);
  return mpi.finish(ganglion::apps::hexapod::hexapod_main(argc, argv, &ranks));
}
