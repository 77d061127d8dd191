// Constructs that are not supported, each refused with the nearest supported form; parsing
// goes on after each.
struct node { int value; struct node *next; int flags : 3; };
int sum(a, b) int a; int b; { return a + b; }
int apply(int (*f)(int), int x) { return x; }
void log(int n, ...) {}
void main() {
  int x = 3, *p = &x;
  char name[] = "mpl";
  int y = *p + p->value + (int) (int *) 0;
  switch (x) { case 1: case 1: break; case x: ; }
  goto nowhere;
  if (iproc) { goto out; }
out:
  while (iproc) { default: ; }
  visible int v;
  typedef plural int pint;
  singular pint z;
}
