/*
** genmisc.h — the built-in genprism and gensky (rad/ private).
** Both write what Radiance's programs write, byte for byte, into out;
** errors come back in err (never printed here, never exit).
*/
#ifndef RAD_GENMISC_H
#define RAD_GENMISC_H

#include "rad/rad.h"

/* genprism: argv[0] is the program name as typed.  A vertex file is
** found relative to dir (NULL = "."); "-" reads the vertices from
** stdin_text (the previous stage of a pipeline). */
int rad_genprism_main(const char *dir, int argc, char **argv,
                      const char *stdin_text, size_t stdin_len, RcBuf *out, RcErr *err);

/* gensky: argv[0] is the program name as typed. */
int rad_gensky_main(int argc, char **argv, RcBuf *out, RcErr *err);

/* "# prog arg ..." as Radiance's printargs writes it: the program's base
** name, each word quoted as spec §3.1 says (genmisc.c). */
void rad_gen_header(RcBuf *out, int argc, char **argv);

/* All of word as a real number (the forms Radiance's scene reader takes);
** 0, or -1 with err naming the program, the option and the word. */
int rad_gen_real(const char *prog, const char *what, const char *word, double *v, RcErr *err);

#endif
