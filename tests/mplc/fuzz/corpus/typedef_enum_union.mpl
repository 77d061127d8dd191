// typedef (plural, struct and array types), enum constants in sizes and labels, unions.
typedef plural int pint;
typedef int row[4];
typedef struct point { int x, y; } point_t;
typedef plural point_t ppoint;
enum color { RED, GREEN = 5, BLUE, LAST = BLUE * 2 };
union bits { float f; unsigned int u; char c[4]; short h[2]; };
pint grid[LAST];
row table[2] = {{1, 2, 3, 4}, {5, 6, 7, 8}};
ppoint pts;
plural union bits pu;
union bits su = {1.5f};
enum color other(enum color c) { return c == RED ? BLUE : RED; }
void main() {
  typedef plural float pfloat;
  pfloat f = iproc * 0.5f;
  pu.f = f;
  pts.x = pu.h[1];
  pts.y = sizeof(row) + sizeof(union bits);
  grid[BLUE] = pts.x + pts.y;
  switch (iproc % 7) { case RED: pts.x = 1; break; case GREEN: pts.x = 2; }
  printf("%d %x %d\n", other(GREEN), su.u, reduceAdd(grid[BLUE]) + table[1][2]);
}
