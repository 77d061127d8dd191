// lesson_plural_if: why a plural if costs both branches. Each PE takes one arm of a plural if:
// PE 0 the first, every other PE the second. Then a singular if, decided by the ACU, takes one
// arm for the whole machine.
//
// Cost: the PEs share one instruction stream. A plural if runs its first arm with the PEs whose
// condition holds enabled and the others idle, then its second arm the other way round, so
// each arm costs its full time whether 1 PE or all 16,383 others take it. A singular if runs
// only the arm it takes. `mpsim run --profile` shows both plural arms ran, at the same cost,
// and that the singular arm not taken never ran. The MP-2's 32-bit ALU makes every arm
// cheaper, not the plural if any less wasteful.

plural float x;

void main() {
  int k;
  x = (float)iproc;
  if (iproc == 0) {
    for (k = 0; k < 8; k++) x = x * 0.5f + 1.0f / (x + 1.0f);
  } else {
    for (k = 0; k < 8; k++) x = x * 0.25f + 2.0f / (x + 2.0f);
  }
  int few = reduceAdd(iproc == 0);
  if (few > 1) {
    for (k = 0; k < 8; k++) x = x * 0.5f + 1.0f / (x + 1.0f);
  } else {
    x = x + 1.0f;
  }
  printf("lesson_plural_if: %d PE took the first arm; x on PE 0 is %.4f\n", few, proc[0].x);
}
