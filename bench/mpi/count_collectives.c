/* The MPI collectives a process makes, by kind, printed at MPI_Finalize to stderr (one line
 * "COLLECTIVES rank R: ..."): an LD_PRELOAD library over the MPI profiling interface, for
 * bench/mpi/count_collectives.sh. Each collective costs a step about alpha log2 N on N ranks,
 * so the cost model (bench/mpi/cost_model.py) counts them from here. After the total, the
 * fluid's own collectives of point-to-point messages (fluid_service/parallel/collectives.hpp),
 * as the messages this rank sends with their tags: on 2 ranks, one a collective. */
#include <mpi.h>
#include <stdio.h>
static long n_bcast, n_ibcast, n_allreduce, n_iallreduce, n_gatherv, n_igatherv, n_allgather,
    n_iallgather, n_gather, n_barrier;
int MPI_Bcast(void* b, int c, MPI_Datatype t, int r, MPI_Comm m) {
  ++n_bcast;
  return PMPI_Bcast(b, c, t, r, m);
}
int MPI_Ibcast(void* b, int c, MPI_Datatype t, int r, MPI_Comm m, MPI_Request* q) {
  ++n_ibcast;
  return PMPI_Ibcast(b, c, t, r, m, q);
}
int MPI_Allreduce(const void* s, void* b, int c, MPI_Datatype t, MPI_Op o, MPI_Comm m) {
  ++n_allreduce;
  return PMPI_Allreduce(s, b, c, t, o, m);
}
int MPI_Iallreduce(const void* s, void* b, int c, MPI_Datatype t, MPI_Op o, MPI_Comm m,
                   MPI_Request* q) {
  ++n_iallreduce;
  return PMPI_Iallreduce(s, b, c, t, o, m, q);
}
int MPI_Igatherv(const void* s, int sc, MPI_Datatype st, void* r, const int* rc, const int* d,
                 MPI_Datatype rt, int root, MPI_Comm m, MPI_Request* q) {
  ++n_igatherv;
  return PMPI_Igatherv(s, sc, st, r, rc, d, rt, root, m, q);
}
int MPI_Gatherv(const void* s, int sc, MPI_Datatype st, void* r, const int* rc, const int* d,
                MPI_Datatype rt, int root, MPI_Comm m) {
  ++n_gatherv;
  return PMPI_Gatherv(s, sc, st, r, rc, d, rt, root, m);
}
int MPI_Iallgather(const void* s, int sc, MPI_Datatype st, void* r, int rc, MPI_Datatype rt,
                   MPI_Comm m, MPI_Request* q) {
  ++n_iallgather;
  return PMPI_Iallgather(s, sc, st, r, rc, rt, m, q);
}
int MPI_Allgather(const void* s, int sc, MPI_Datatype st, void* r, int rc, MPI_Datatype rt,
                  MPI_Comm m) {
  ++n_allgather;
  return PMPI_Allgather(s, sc, st, r, rc, rt, m);
}
int MPI_Gather(const void* s, int sc, MPI_Datatype st, void* r, int rc, MPI_Datatype rt, int root,
               MPI_Comm m) {
  ++n_gather;
  return PMPI_Gather(s, sc, st, r, rc, rt, root, m);
}
int MPI_Barrier(MPI_Comm m) {
  ++n_barrier;
  return PMPI_Barrier(m);
}
/* tags 10-15: the row sums' gather, the items' gather, the windows' allgather, the "every block
 * physical?" votes, the maxima, the agreements after a call (mpi_team.cpp, ranks.cpp) */
static long n_tag[6];
int MPI_Isend(const void* b, int c, MPI_Datatype t, int d, int tag, MPI_Comm m, MPI_Request* q) {
  if (tag >= 10 && tag <= 15) ++n_tag[tag - 10];
  return PMPI_Isend(b, c, t, d, tag, m, q);
}
int MPI_Finalize(void) {
  int r;
  PMPI_Comm_rank(MPI_COMM_WORLD, &r);
  fprintf(stderr,
          "COLLECTIVES rank %d: bcast %ld ibcast %ld allreduce %ld iallreduce %ld gatherv %ld "
          "igatherv %ld allgather %ld iallgather %ld gather %ld barrier %ld total %ld gather_rows "
          "%ld gather_items %ld allgather_windows %ld min_votes %ld min_max %ld min_agree %ld\n",
          r, n_bcast, n_ibcast, n_allreduce, n_iallreduce, n_gatherv, n_igatherv, n_allgather,
          n_iallgather, n_gather, n_barrier,
          n_bcast + n_ibcast + n_allreduce + n_iallreduce + n_gatherv + n_igatherv + n_allgather +
              n_iallgather + n_gather + n_barrier,
          n_tag[0], n_tag[1], n_tag[2], n_tag[3], n_tag[4], n_tag[5]);
  return PMPI_Finalize();
}
