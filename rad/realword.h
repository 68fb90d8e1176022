/*
** realword.h — real argument words to doubles (realword.c).
** Private to rad/ (used by read.c).
*/
#ifndef RAD_REALWORD_H
#define RAD_REALWORD_H

/* If w is a real word (rc_is_real_word's syntax) set *v to exactly what
** strtod(w, NULL) returns and return 1; else return 0. */
int rad_real_word(const char *w, double *v);

#endif
