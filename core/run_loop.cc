// The step loop the moored and the towed run share (run_internal.h, run_structure()).
//
// Each step: the world advances (interruptibly, polling the observer between batches of
// contacts), the run reads the structure's state, the statistics take it, the series
// and the frames get what is due, and every 200 steps the run tidies up (floes that
// have left, the mooring's range). The observer is asked by work done and once more
// after the last step, so that a run always ends on a report of the whole.
#include <cmath>

#include "core/run_internal.h"

namespace icedem::internal {

Status run_structure(const Scenario& s, size_t rows, double dt_cap, World* world,
                     const StructureRun& run, RunObserver* observer, RunResult* result,
                     LoadStatistics* support_load) {
  if (Status st = choose_time_step(s, world, dt_cap); !st.ok()) return st;
  const double dt = world->time_step();
  const auto steps = static_cast<int64_t>(std::ceil(s.duration_s / dt - 1e-9));

  Recorder rec(run.channels, s.output.interval_s, rows, s.output.frames, s.duration_s);
  SampleStats ice_stats, support_stats;
  OffsetSummary offset;
  NumericsSummary& num = result->summary.numerics;
  num.time_step_s = dt;
  // The frame at t = 0 shows the outlines as given, before the forces are evaluated.
  if (rec.frame_due(0.0)) rec.add_frame(snapshot(*world, 0.0, run.frame_lines(0.0)));
  std::vector<double> row;
  StructureState state;
  // Row 0, the initial configuration: the loads of the forces evaluated at t = 0 (the
  // same evaluation the first step starts from).
  if (Status st = start_world(world, observer); !st.ok()) return st;
  if (Status st = run.read(0.0, &state, &row); !st.ok()) return st;
  rec.offer(0.0, row);
  WorkPoll poll;
  double done = 0.0;  // the fraction the observer is shown from inside a step
  const World::KeepGoing keep_going = keep_going_within_step(observer, &done, run.message);
  for (int64_t n = 0; n < steps; ++n) {
    done = static_cast<double>(n) / static_cast<double>(steps);
    if (!world->step(keep_going)) return Status::Cancelled("the run was cancelled");
    const double t = world->time();
    if (Status st = run.read(t, &state, &row); !st.ok()) return st;
    ice_stats.add(norm(state.ice.force));
    support_stats.add(state.support_n);
    record_step(*world, state.offset_m, state.yaw_rad, &offset, &num);
    rec.offer(t, row);
    if (rec.frame_due(t)) rec.add_frame(snapshot(*world, t, run.frame_lines(t)));
    const bool poll_now = poll.step(world->floe_count());
    const bool last = n + 1 == steps;
    if ((n + 1) % 200 == 0 || (last && run.tidy_after_last_step)) {
      Result<int> left = run.tidy();
      if (!left.ok()) return left.status();
      num.outflow_floes += *left;
    }
    if (poll_now || last) {
      if (!report_progress(observer, static_cast<double>(n + 1) / static_cast<double>(steps),
                           run.message)) {
        return Status::Cancelled("the run was cancelled");
      }
    }
  }
  num.steps = steps;
  rec.finish();
  result->summary.ice_load = ice_stats.summarize();
  *support_load = support_stats.summarize();
  result->summary.offset = offset;
  result->series = rec.take_series();
  result->frames = rec.take_frames();
  return Status::Ok();
}

}  // namespace icedem::internal
