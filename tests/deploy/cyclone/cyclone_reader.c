/* An Eclipse Cyclone DDS subscriber of mapunc/map and mapunc/predictions,
 * built from the project's idl/ by Cyclone's idlc: what another DDS vendor
 * (or a ROS 2 node on rmw_cyclonedds) sees of the running services. One line
 * per sample on stdout with what the test compares with the Fast DDS side:
 *
 *   map SEQ STAMP_NS RECV_MONO_NS ELEMENTS VERTICES FINITE VERTEX_SUM MAX_ABS_X
 *       MAX_ABS_Y RANGE_X RANGE_Y VALID CLASSES
 *   predictions SEQ STAMP_NS RECV_MONO_NS AGENTS MODES POINTS FINITE POINT_SUM
 *       MIN_MODES MAX_MODES MIN_POINTS MAX_POINTS WORST_PROB_SUM_ERROR
 *
 * Usage: cyclone_reader DOMAIN native|ros2   (CYCLONEDDS_URI keeps it on
 * loopback; stops on SIGINT/SIGTERM.) */
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "dds/dds.h"
#include "mapunc_map.h"
#include "mapunc_prediction.h"

static volatile sig_atomic_t stop_requested = 0;
static void on_signal(int sig) {
  (void)sig;
  stop_requested = 1;
}

static long long mono_ns(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (long long)ts.tv_sec * 1000000000LL + ts.tv_nsec;
}

/* The topic under the chosen naming; under ros2 the type is registered as
 * rosidl names it (mapunc::msg::dds_::<Type>_), the layout unchanged. */
static dds_entity_t make_topic(dds_entity_t participant, const dds_topic_descriptor_t* desc,
                               const char* name, const char* type, int ros2,
                               dds_topic_descriptor_t* storage) {
  char topic_name[128];
  memcpy(storage, desc, sizeof *storage); /* its members are const: no assignment */
  if (ros2) {
    storage->m_typename = type;
    snprintf(topic_name, sizeof topic_name, "rt/%s", name);
  } else {
    snprintf(topic_name, sizeof topic_name, "%s", name);
  }
  dds_entity_t t = dds_create_topic(participant, storage, topic_name, NULL, NULL);
  if (t < 0) {
    fprintf(stderr, "cyclone_reader: dds_create_topic(%s): %s\n", topic_name, dds_strretcode(-t));
    exit(1);
  }
  return t;
}

/* Reliable, keeping enough history that the reader itself drops nothing;
 * transient-local for the map, as the mapper offers it. */
static dds_entity_t make_reader(dds_entity_t participant, dds_entity_t topic, int transient) {
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 64);
  dds_qset_durability(qos, transient ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_entity_t r = dds_create_reader(participant, topic, qos, NULL);
  dds_delete_qos(qos);
  if (r < 0) {
    fprintf(stderr, "cyclone_reader: dds_create_reader: %s\n", dds_strretcode(-r));
    exit(1);
  }
  return r;
}

static void print_map(const mapunc_msg_ProbVectorMap* m, long long recv) {
  unsigned vertices = 0;
  int finite = 1;
  double sum = 0.0, max_x = 0.0, max_y = 0.0;
  for (uint32_t e = 0; e < m->elements._length; ++e) {
    const mapunc_msg_MapElement* el = &m->elements._buffer[e];
    for (uint32_t v = 0; v < el->vertices._length; ++v) {
      const mapunc_msg_MapVertex* p = &el->vertices._buffer[v];
      const float c[4] = {p->x_m, p->y_m, p->b_x_m, p->b_y_m};
      for (int k = 0; k < 4; ++k) finite &= isfinite(c[k]) != 0;
      sum += (double)p->x_m + (double)p->y_m;
      if (fabs(p->x_m) > max_x) max_x = fabs(p->x_m);
      if (fabs(p->y_m) > max_y) max_y = fabs(p->y_m);
      ++vertices;
    }
  }
  printf("map %u %lld %lld %u %u %d %.6f %.6f %.6f %.3f %.3f %d %u\n", m->header.seq,
         (long long)m->header.stamp_ns, recv, m->elements._length, vertices, finite, sum, max_x,
         max_y, m->range_x_m, m->range_y_m, m->valid ? 1 : 0, m->class_names._length);
}

static void print_predictions(const mapunc_msg_PredictedTrajectories* p, long long recv) {
  unsigned modes = 0, points = 0, min_modes = 0, max_modes = 0, min_points = 0, max_points = 0;
  int finite = 1, first = 1;
  double sum = 0.0, worst = 0.0;
  for (uint32_t a = 0; a < p->agents._length; ++a) {
    const mapunc_msg_AgentPrediction* ag = &p->agents._buffer[a];
    double prob = 0.0;
    if (a == 0 || ag->modes._length < min_modes) min_modes = ag->modes._length;
    if (ag->modes._length > max_modes) max_modes = ag->modes._length;
    for (uint32_t m = 0; m < ag->modes._length; ++m) {
      const mapunc_msg_TrajectoryMode* mo = &ag->modes._buffer[m];
      prob += mo->probability;
      if (first || mo->points._length < min_points) min_points = mo->points._length;
      if (mo->points._length > max_points) max_points = mo->points._length;
      first = 0;
      for (uint32_t k = 0; k < mo->points._length; ++k) {
        const mapunc_msg_TrajectoryPoint* q = &mo->points._buffer[k];
        finite &= isfinite(q->x_m) && isfinite(q->y_m) && isfinite(q->b_x_m) && isfinite(q->b_y_m);
        sum += (double)q->x_m + (double)q->y_m;
        ++points;
      }
      ++modes;
    }
    if (fabs(prob - 1.0) > worst) worst = fabs(prob - 1.0);
  }
  printf("predictions %u %lld %lld %u %u %u %d %.6f %u %u %u %u %.6f\n", p->header.seq,
         (long long)p->header.stamp_ns, recv, p->agents._length, modes, points, finite, sum,
         min_modes, max_modes, min_points, max_points, worst);
}

#define BATCH 16

int main(int argc, char** argv) {
  if (argc != 3 || (strcmp(argv[2], "native") != 0 && strcmp(argv[2], "ros2") != 0)) {
    fprintf(stderr, "usage: cyclone_reader DOMAIN native|ros2\n");
    return 2;
  }
  const int ros2 = strcmp(argv[2], "ros2") == 0;
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  setvbuf(stdout, NULL, _IOLBF, 0);

  const dds_entity_t participant =
      dds_create_participant((dds_domainid_t)atoi(argv[1]), NULL, NULL);
  if (participant < 0) {
    fprintf(stderr, "cyclone_reader: dds_create_participant: %s\n", dds_strretcode(-participant));
    return 1;
  }
  dds_topic_descriptor_t map_desc, pred_desc;
  const dds_entity_t map_topic =
      make_topic(participant, &mapunc_msg_ProbVectorMap_desc, "mapunc/map",
                 "mapunc::msg::dds_::ProbVectorMap_", ros2, &map_desc);
  const dds_entity_t pred_topic =
      make_topic(participant, &mapunc_msg_PredictedTrajectories_desc, "mapunc/predictions",
                 "mapunc::msg::dds_::PredictedTrajectories_", ros2, &pred_desc);
  const dds_entity_t map_reader = make_reader(participant, map_topic, 1);
  const dds_entity_t pred_reader = make_reader(participant, pred_topic, 0);

  const dds_entity_t waitset = dds_create_waitset(participant);
  const dds_entity_t map_cond = dds_create_readcondition(map_reader, DDS_ANY_STATE);
  const dds_entity_t pred_cond = dds_create_readcondition(pred_reader, DDS_ANY_STATE);
  dds_waitset_attach(waitset, map_cond, map_reader);
  dds_waitset_attach(waitset, pred_cond, pred_reader);
  fprintf(stderr, "cyclone_reader: domain %s, %s naming, waiting for samples\n", argv[1], argv[2]);

  while (!stop_requested) {
    dds_waitset_wait(waitset, NULL, 0, DDS_MSECS(100));
    for (int which = 0; which < 2; ++which) {
      const dds_entity_t reader = which == 0 ? map_reader : pred_reader;
      void* samples[BATCH] = {NULL};
      dds_sample_info_t infos[BATCH];
      const dds_return_t n = dds_take(reader, samples, infos, BATCH, BATCH); /* loaned */
      if (n < 0) {
        fprintf(stderr, "cyclone_reader: dds_take: %s\n", dds_strretcode(-n));
        return 1;
      }
      const long long recv = mono_ns();
      for (dds_return_t i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        if (which == 0)
          print_map((const mapunc_msg_ProbVectorMap*)samples[i], recv);
        else
          print_predictions((const mapunc_msg_PredictedTrajectories*)samples[i], recv);
      }
      if (n > 0) dds_return_loan(reader, samples, n);
    }
  }
  dds_delete(participant);
  return 0;
}
