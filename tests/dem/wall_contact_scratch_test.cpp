// The contact pass allocates nothing once its buffers have grown: the wall kernel keeps its working space
// (WallContactScratch) and the two contact lists between cycles. Counted with a replaced global operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <utility>

#include "demfdm/dem/contact_features.hpp"
#include "demfdm/dem/wall_contact_kernel.hpp"
#include "test_assemblies.hpp"

namespace {
std::atomic<std::size_t> allocation_count{0};
}  // namespace

void* operator new(std::size_t size) {
  allocation_count.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace demfdm::dem {
namespace {

using testing::add_pressed_lattice;
using testing::gravel;
using testing::steel;

// A lattice pressed against all four walls under gravity: every outer ball keeps its wall contacts.
Model pressed_box(const ContactFeatures& features) {
  ModelSettings s;
  s.gravity_y = -9.81;
  s.features = features;
  WallMaterial wall = steel(0.3);
  wall.damping_ratio_normal = 0.1;
  wall.rolling_friction = 0.1;
  Model m(s, {gravel()}, {wall});
  add_pressed_lattice(m, 8, 8, 0.005, 0.002);
  m.run(50);
  return m;
}

TEST(WallContactScratch, WallKernelAllocatesNothingOnceWarm) {
  for (const ContactFeatures features : {ContactFeatures{}, ContactFeatures{.rolling = true, .viscous = true,
                                                                             .energy = true}}) {
    Model m = pressed_box(features);
    BallState balls = m.balls();
    WallSystem walls = m.walls();
    const std::vector<PairParameters> parameters = {wall_pair_parameters(m.wall_materials()[0])};
    WallContactList previous = m.wall_contacts(), contacts;
    WallContactScratch scratch;
    ContactPassResult warm;
    wall_contact_forces(balls, walls, m.neighbours(), parameters, previous, contacts, scratch, m.last_cycle().timestep,
                        features, warm);
    ASSERT_GT(contacts.size(), 20u);  // the outer balls of an 8 x 8 lattice touch the walls
    std::swap(previous, contacts);

    const std::size_t before = allocation_count.load();
    ContactPassResult result;
    wall_contact_forces(balls, walls, m.neighbours(), parameters, previous, contacts, scratch, m.last_cycle().timestep,
                        features, result);
    EXPECT_EQ(allocation_count.load() - before, 0u);
    EXPECT_EQ(contacts.size(), previous.size());
  }
}

TEST(WallContactScratch, CycleWithoutRebuildAllocatesNothing) {
  Model m = pressed_box({});
  const std::uint64_t builds = m.neighbours().build_count;
  const std::size_t before = allocation_count.load();
  m.run(20);
  ASSERT_EQ(m.neighbours().build_count, builds);  // a rebuild may allocate; this lattice barely moves
  EXPECT_EQ(allocation_count.load() - before, 0u);
  EXPECT_GT(m.last_cycle().wall_contacts, 20u);
}

// The replaced operator new is the one this binary uses, so the zero counts above can fail.
TEST(WallContactScratch, CounterSeesAllocations) {
  const std::size_t before = allocation_count.load();
  std::vector<double> grown;
  grown.reserve(16);
  EXPECT_EQ(allocation_count.load() - before, 1u);
}

// Every feature set maps to its own instantiation, and rolling resistance, acting on spins, is off without rotation.
TEST(ContactFeatureDispatch, IndexRoundTrips) {
  for (std::size_t index = 0; index < kContactFeatureCombinations; ++index) {
    const ContactFeatures f = contact_features_of_index(index);
    const ContactFeatures back = contact_features_of_index(contact_feature_index(f));
    EXPECT_EQ(back.rotation, f.rotation);
    EXPECT_EQ(back.shear, f.shear);
    EXPECT_EQ(back.viscous, f.viscous);
    EXPECT_EQ(back.energy, f.energy);
    EXPECT_EQ(back.rolling, f.rolling && f.rotation);
  }
}

}  // namespace
}  // namespace demfdm::dem
