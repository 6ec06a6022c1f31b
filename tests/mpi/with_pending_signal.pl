# Starts a program with SIGTERM already pending on one rank of an MPI job (or on every rank), as
# tests/pending_signal_support.h does for one process: the signal is blocked, sent, and kept across exec,
# and the program's own handler (runtime/stop_signals.h) unblocks it before its first run.
#   perl with_pending_signal.pl RANK|all PROGRAM ARGS...
use strict;
use warnings;
use POSIX qw(sigprocmask SIG_BLOCK SIGTERM);
my $rank = shift @ARGV;
if ($rank eq 'all' || ($ENV{OMPI_COMM_WORLD_RANK} // '') eq $rank) {
  sigprocmask(SIG_BLOCK, POSIX::SigSet->new(SIGTERM)) or die "sigprocmask: $!";
  kill 'TERM', $$;
}
exec @ARGV or die "exec $ARGV[0]: $!";
