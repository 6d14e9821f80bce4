# Sourced by the bench scripts (`. "$(dirname "$0")/timed_run.sh"`), not run.
# timed_run FILE COMMAND [ARG...]: appends to FILE the machine's load (uptime), the command's
# output and its wall and CPU time (/usr/bin/time), and the load again: the times of a shared
# machine mean little without the load they ran under. Returns the command's exit status.
timed_run() {
  timed_run_file=$1
  shift
  uptime >> "$timed_run_file"
  timed_run_status=0
  /usr/bin/time -f "time: wall %e s user %U s sys %S s" "$@" >> "$timed_run_file" 2>&1 || timed_run_status=$?
  uptime >> "$timed_run_file"
  return $timed_run_status
}
