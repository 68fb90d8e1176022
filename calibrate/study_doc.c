/*
** study_doc.c — the README's summary: what the study found.
*/
#include "calibrate/study.h"

void study_findings(const StudyCfg *c, RcBuf *md)
{
    (void)c;
    rc_buf_puts(md, "\n## Summary\n\n(to be written)\n");
}
