// sim::ThreadGovernor against a scripted machine (clock and other processes' runnable threads):
// a change needs two polls in a row that agree, a newly seen change is looked at again after a
// tenth of the period, a transient neighbour or an unknown count changes nothing, one thread is
// the floor.
#include <gtest/gtest.h>

#include "sim/threads.hpp"

using lbde::sim::ThreadGovernor;

namespace {

struct Script {
  double t = 0.0;
  int others = 0;
  int looks = 0;  // how often the governor read the machine
};

ThreadGovernor governor(Script& s, int max_threads, int cpus) {
  ThreadGovernor::Probe p;
  p.now = [&s] { return s.t; };
  p.others = [&s] {
    ++s.looks;
    return s.others;
  };
  p.cpus = cpus;
  return ThreadGovernor(max_threads, 0.1, p);
}

}  // namespace

TEST(ThreadGovernor, ABusyMachineAtTheStartIsLeftWithinATenthOfThePeriod) {
  Script s;
  s.others = 1;  // another process holds one of the two CPUs from the start
  ThreadGovernor g = governor(s, 2, 2);
  EXPECT_EQ(g.poll(), 2);  // the first look (before the first step): pending
  EXPECT_EQ(s.looks, 1);
  s.t = 0.005;
  EXPECT_EQ(g.poll(), 2);  // not due yet: no look
  EXPECT_EQ(s.looks, 1);
  s.t = 0.011;
  EXPECT_EQ(g.poll(), 1);  // the second look agrees
  EXPECT_EQ(s.looks, 2);
  EXPECT_EQ(g.reductions(), 1);
  EXPECT_EQ(g.fewest(), 1);
  s.others = 0;  // the neighbour ends
  s.t = 0.05;
  EXPECT_EQ(g.poll(), 1);  // no change pending: the next look is a whole period later
  EXPECT_EQ(s.looks, 2);
  s.t = 0.115;
  EXPECT_EQ(g.poll(), 1);  // pending
  EXPECT_EQ(s.looks, 3);
  s.t = 0.13;
  EXPECT_EQ(g.poll(), 2);
  EXPECT_EQ(s.looks, 4);
  EXPECT_EQ(g.reductions(), 1);
}

TEST(ThreadGovernor, TransientNeighboursAndUnknownCountsChangeNothingAndOneThreadIsTheFloor) {
  Script s;
  ThreadGovernor g = governor(s, 4, 4);
  EXPECT_EQ(g.poll(), 4);
  s.others = 2, s.t = 0.2;
  EXPECT_EQ(g.poll(), 4);  // pending 2
  s.others = 0, s.t = 0.22;
  EXPECT_EQ(g.poll(), 4);  // gone at the second look: cancelled
  EXPECT_EQ(s.looks, 3);
  s.others = 2, s.t = 0.33;
  EXPECT_EQ(g.poll(), 4);  // one look after a cancel is a new pending change, not a confirmation
  EXPECT_EQ(s.looks, 4);
  s.others = 6, s.t = 0.35;
  EXPECT_EQ(g.poll(), 4);  // another change while one was pending: pending 1, looked at a period later
  EXPECT_EQ(s.looks, 5);
  s.t = 0.36;
  EXPECT_EQ(g.poll(), 4);
  EXPECT_EQ(s.looks, 5);
  s.t = 0.46;
  EXPECT_EQ(g.poll(), 1);  // 4 CPUs - 6 others: never below one thread
  EXPECT_EQ(g.reductions(), 1);
  s.others = -1, s.t = 0.57;
  EXPECT_EQ(g.poll(), 1);  // unknown, twice: nothing changes
  s.t = 0.68;
  EXPECT_EQ(g.poll(), 1);
  EXPECT_EQ(s.looks, 8);
  s.others = 1, s.t = 0.79;
  EXPECT_EQ(g.poll(), 1);  // pending 3
  s.others = -1, s.t = 0.81;
  EXPECT_EQ(g.poll(), 1);  // unknown: the pending change stays pending
  s.others = 1, s.t = 0.92;
  EXPECT_EQ(g.poll(), 3);  // the CPUs the others leave
  EXPECT_EQ(g.reductions(), 1);
  EXPECT_EQ(g.fewest(), 1);
}

TEST(ThreadGovernor, OneThreadNeverLooks) {
  Script s;
  s.others = 5;
  ThreadGovernor g = governor(s, 1, 2);
  for (int k = 0; k < 5; ++k, s.t += 1.0) EXPECT_EQ(g.poll(), 1);
  EXPECT_EQ(s.looks, 0);
}
