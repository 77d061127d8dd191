// lesson_neighbours: why an X-net shift beats the router for neighbours. Every PE reads its
// east neighbour's word twice: over the X-net, and through the router from the same PE. Then
// it reads the word of the PE 8 steps east over the X-net.
//
// Cost: the X-net links every PE to its eight neighbours, so a shift moves every PE's word at
// once, bit-serially: a set-up and 32 bit times, and a few clocks for each hop further. The
// router serves a cluster's 16 PEs one at a time through its port and opens a circuit for each
// through three stages: 16 rounds at least, and a fetch brings the word back on the same
// circuit. `mpsim run --profile` shows the lines' cycles side by side. The MP-2's X-net and
// router are the MP-1's: the ratio is nearly the same (the fetch reads the target's memory,
// which is faster on the MP-2).

plural int word;

void main() {
  word = iproc * 7 + 3;
  plural int east = (iyproc * nxproc) + (ixproc + 1) % nxproc;
  plural int east8 = (iyproc * nxproc) + (ixproc + 8) % nxproc;

  plural int by_xnet = xnetE[1].word;
  plural int by_router = router[east].word;
  plural int by_xnet8 = xnetE[8].word;

  int wrong = reduceAdd(by_xnet != by_router || by_xnet != east * 7 + 3 || by_xnet8 != east8 * 7 + 3);
  printf("lesson_neighbours: %d PEs read a wrong word\n", wrong);
}
