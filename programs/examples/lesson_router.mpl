// lesson_router: why a router permutation costs what it does. Every PE sends one word through
// the global router, three times: to itself, to the PE one cluster row down, and to its mirror
// across the diagonal (the transpose). Each is a permutation: no two PEs share a target.
//
// Cost: the 16 PEs of a cluster share one router port, so no permutation can take fewer than
// 16 rounds (the lower bound); the identity and the shift take exactly that. The transpose
// sends a board's clusters to the same few wires of the network's stages, which serve one
// circuit each per round: it takes 8 times the rounds. `mpsim run --profile` shows the three
// lines' cycles side by side. The router is the same on the MP-1 and the MP-2.

plural int inbox;

void main() {
  plural int down = (iproc + 4 * nxproc) % nproc;    // one cluster row (4 PE rows) down
  plural int mirror = ixproc * nxproc + iyproc;       // (x, y) -> (y, x)
  int wrong = 0;

  router[iproc].inbox = iproc;
  wrong += reduceAdd(inbox != iproc);
  router[down].inbox = iproc;
  wrong += reduceAdd(inbox != (iproc + nproc - 4 * nxproc) % nproc);
  router[mirror].inbox = iproc;
  wrong += reduceAdd(inbox != ixproc * nxproc + iyproc);

  printf("lesson_router: three permutations of %d PEs, %d PEs got a wrong word\n", nproc, wrong);
}
