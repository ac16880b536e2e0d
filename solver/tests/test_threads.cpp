// sim::ThreadGovernor against a scripted machine (clock and other processes' runnable threads):
// a change needs two polls in a row that agree, a pending change is looked at again after a tenth
// of the period, a transient neighbour changes nothing, an unknown count changes nothing.
#include <gtest/gtest.h>

#include <vector>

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
  EXPECT_EQ(g.reductions(), 1);
  EXPECT_EQ(g.fewest(), 1);
  s.others = 0;  // the neighbour ends
  s.t = 0.05;
  EXPECT_EQ(g.poll(), 1);  // no change pending: the next look is a whole period later
  EXPECT_EQ(s.looks, 2);
  s.t = 0.111;
  EXPECT_EQ(g.poll(), 1);  // pending
  s.t = 0.122;
  EXPECT_EQ(g.poll(), 2);
  EXPECT_EQ(g.reductions(), 1);
}

TEST(ThreadGovernor, ATransientNeighbourOrAnUnknownCountChangesNothing) {
  Script s;
  ThreadGovernor g = governor(s, 4, 4);
  EXPECT_EQ(g.poll(), 4);
  s.others = 2, s.t = 0.2;
  EXPECT_EQ(g.poll(), 4);  // pending 2
  s.others = 0, s.t = 0.22;
  EXPECT_EQ(g.poll(), 4);  // gone at the second look
  s.others = -1, s.t = 0.4;
  EXPECT_EQ(g.poll(), 4);
  s.others = 3, s.t = 0.6;
  EXPECT_EQ(g.poll(), 4);
  s.t = 0.62;
  EXPECT_EQ(g.poll(), 1);  // never below one thread
  s.others = 1, s.t = 0.8;
  EXPECT_EQ(g.poll(), 1);
  s.t = 0.82;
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
