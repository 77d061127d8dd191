// A plural switch: every case runs with the PEs whose value matches or that fell through;
// break leaves the switch, continue the plural loop around it, return the function.
plural int classify(plural int v) {
  switch (v & 3) { case 0: return 10; case 1: v += 5; case 2: return v; }
  return -1;
}
void main() {
  plural int v = iproc % 11, acc = 0, i;
  int runs = 0;
  switch (v) {
    case 1: acc += 1;
    case 2: acc += 2; break;
    case 3: if (iproc & 1) break; acc += 30;
    default: acc += 100; runs++;
    case 7: case 8: acc += 1000; break;
  }
  for (i = 0; i < v; i++)
    switch ((i + iproc) % 5) {
      case 0: continue;
      case 1: acc += i; break;
      default: switch (iproc % 2) { case 1: acc += 7; }
    }
  acc += classify(iproc);
  printf("%d %d\n", reduceAdd(acc), runs);
}
