/*
** gensky.c — Radiance's gensky: a CIE sky (clear, intermediate, overcast
** or uniform) as a brightfunc of skybright.cal, with a sun source for the
** clear and intermediate skies.  The sun's place comes from a date and a
** time (standard time with an optional zone, or solar time with '+'), or
** directly from -ang altitude azimuth.
**
** Output is Radiance's byte for byte, so every formula keeps Radiance's
** constants and order of operations (the solar geometry of its sun.c, the
** Michalsky almanac algorithm when -y gives a year), with fma() wherever
** the stock build (gcc -O3 -mfma) fuses a multiply and an add.  Differences on
** purpose: words that are no number, and options missing their value, are
** errors here, where Radiance reads 0 or past the end of its arguments.
*/
#include "rad/genmisc.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#define SKY_PI   3.14159265358979323846
#define SKY_DEG  (SKY_PI/180.)
#define SKY_EFFICACY 203.       /* lm/W, Radiance's D65 value used for skylight */
#define SUN_EFFICACY 208.       /* lm/W, illuminant B */

enum { SKY_CLEAR = 1, SKY_OVER, SKY_UNIF, SKY_INTER };

/* Time zones gensky knows, with their standard meridians (degrees west).
** The order matters: names that appear twice resolve to the first. */
static const struct { const char *name; double meridian; } ZONES[] = {
    {"YST", 135}, {"YDT", 120}, {"PST", 120}, {"PDT", 105},
    {"MST", 105}, {"MDT", 90}, {"CST", 90}, {"CDT", 75},
    {"EST", 75}, {"EDT", 60}, {"AST", 60}, {"ADT", 45},
    {"NST", 52.5}, {"NDT", 37.5}, {"GMT", 0}, {"BST", -15},
    {"CET", -15}, {"CEST", -30}, {"EET", -30}, {"EEST", -45},
    {"AST", -45}, {"ADT", -60}, {"GST", -60}, {"GDT", -75},
    {"IST", -82.5}, {"IDT", -97.5}, {"JST", -135}, {"NDT", -150},
    {"NZST", -180}, {"NZDT", -195},
};
#define NZONES (sizeof ZONES / sizeof ZONES[0])

typedef struct Sky {
    const char *prog;
    int    year, month, day;    /* month 0: angles given with -ang */
    double hour;
    int    solar_time;          /* hour is solar time ('+') */
    double alt, azi;            /* sun, radians */
    int    type, dosun;
    double zenith;  int zenith_units;   /* -b/-B: 1 radiance, -1 irradiance */
    double solar;   int solar_units;    /* -r/-R */
    double turbidity, ground_refl;
    double lat, lon, meridian;  /* site, radians (west positive) */
    double sundir[3], ground, F2;
} Sky;

static int overcast(const Sky *s)
{
    return s->type == SKY_OVER || s->type == SKY_UNIF;
}

/* ---- the sun's position (Radiance's sun.c formulas) ------------------------ */

static int day_of_year(int month, int day)
{
    static const short before[12] = {0,31,59,90,120,151,181,212,243,273,304,334};
    return before[month - 1] + day;
}

static double solar_time_shift(const Sky *s, int jd)
{
    double d = fma(0.170, sin((4.*SKY_PI/373.) * (jd - 80)),
                   -(0.129 * sin((2.*SKY_PI/355.) * (jd - 8))));
    return fma(12./SKY_PI, s->meridian - s->lon, d);
}

static double declination(int jd)
{
    return 0.4093 * sin((2.*SKY_PI/365.) * (jd - 81));
}

static double altitude_of(const Sky *s, double sd, double st)
{
    return asin(fma(sin(s->lat), sin(sd), -(cos(s->lat) * cos(sd) * cos(st*(SKY_PI/12.)))));
}

static double azimuth_of(const Sky *s, double sd, double st)
{
    return -atan2(cos(sd)*sin(st*(SKY_PI/12.)),
                  fma(-cos(s->lat), sin(sd), -(sin(s->lat)*cos(sd)*cos(st*(SKY_PI/12.)))));
}

static double wrap_to(double r, double period)
{
    while (r < 0)
        r += period;
    while (r >= period)
        r -= period;
    return r;
}

/* Days from noon UT on 1 January 2000 (the almanac's epoch). */
static double almanac_date(const Sky *s)
{
    int jd = day_of_year(s->month, s->day);
    double hour = s->hour;
    jd += (s->month > 2) & !(s->year & 3);
    jd += (s->year - 1949)*365 + (s->year - 1949)/4;
    hour = fma(s->meridian, 12./SKY_PI, hour);
    return fma(hour, 1./24., (double)jd) + (2432916.5-2451545.);
}

/* Michalsky's declination, and the solar time when st is not NULL. */
static double almanac_declination(const Sky *s, double mjd, double *st)
{
    double L = wrap_to(fma(0.9856474*SKY_DEG, mjd, 280.460*SKY_DEG), 2.*SKY_PI);
    double g = wrap_to(fma(0.9856003*SKY_DEG, mjd, 357.528*SKY_DEG), 2.*SKY_PI);
    double l = fma(0.020*SKY_DEG, sin(2.*g), fma(1.915*SKY_DEG, sin(g), L));
    double ep = fma(-(4e-7*SKY_DEG), mjd, 23.439*SKY_DEG);
    double sin_l = sin(l);
    if (st) {
        double ra = atan2(sin_l*cos(ep), cos(l));
        double utime = fma(24., mjd - floor(mjd), 12.);
        double gmst = fma(0.0657098242, mjd, 6.697375) + utime;
        double lmst = fma(-s->lon, 12./SKY_PI, gmst);
        *st = wrap_to(fma(-ra, 12./SKY_PI, lmst) + 12., 24.);
    }
    return asin(sin(ep)*sin_l);
}

static void sun_from_date(Sky *s, RcBuf *out)
{
    double sd, st = s->hour;
    if (s->year) {
        double mjd = almanac_date(s);
        sd = almanac_declination(s, mjd, s->solar_time ? NULL : &st);
    } else {
        int jd = day_of_year(s->month, s->day);
        sd = declination(jd);
        if (!s->solar_time)
            st = s->hour + solar_time_shift(s, jd);
    }
    s->alt = altitude_of(s, sd, st);
    s->azi = azimuth_of(s, sd, st);
    rc_buf_printf(out, "# Local solar time: %.2f\n", st);
    rc_buf_printf(out, "# Solar altitude and azimuth: %.1f %.1f\n",
                  180./SKY_PI*s->alt, 180./SKY_PI*s->azi);
}

/* ---- sky brightness ------------------------------------------------------------ */

/* Polynomial fit of the sky's integral (E0*F2/L0) in the sun's altitude. */
static double sky_integral(const Sky *s)
{
    static const double fit[2][5] = {
        {2.766521, 0.547665, -0.369832, 0.009237, 0.059229},   /* clear */
        {3.5556, -2.7152, -1.3081, 1.0660, 0.60227},           /* intermediate */
    };
    const double *c = fit[s->type == SKY_INTER];
    double x = (s->alt - SKY_PI/4.0)/(SKY_PI/4.0), v = c[4];
    int i;
    for (i = 3; i >= 0; i--)
        v = fma(v, x, c[i]);
    return v;
}

static double normalization(Sky *s)
{
    const double alt = s->alt, *d = s->sundir;
    switch (s->type) {
    case SKY_UNIF:
        return 1.0;
    case SKY_OVER:
        return 0.777778;
    case SKY_CLEAR:
        s->F2 = 0.274*fma(0.45*d[2], d[2], fma(10.0, exp(-3.0*(SKY_PI/2.0-alt)), 0.91));
        break;
    default:
        s->F2 = fma(.9891, sin(fma(2.6, alt, .3119)), 2.739) *
                exp(-(SKY_PI/2.0-alt)*fma(1.48, alt, .4441));
        break;
    }
    return sky_integral(s)/s->F2/SKY_PI;
}

static void zenith_brightness(Sky *s, double norm)
{
    if (s->zenith_units == -1) {
        s->zenith /= norm*SKY_PI;
        return;
    }
    if (s->zenith_units == 1)
        return;
    if (overcast(s))
        s->zenith = fma(8.6, s->sundir[2], .123);
    else
        s->zenith = fma(fma(1.376, s->turbidity, -1.81), tan(s->alt), 0.38);
    if (s->type == SKY_INTER)
        s->zenith = (fma(8.6, s->sundir[2], s->zenith) + .123)/2.0;
    if (s->zenith < 0.0)
        s->zenith = 0.0;
    else
        s->zenith *= 1000.0/SKY_EFFICACY;
}

/* The sun's radiance and its share of the ground's; no sun below the
** horizon, under an overcast sky, or when -r/-R asked for none. */
static void sun_brightness(Sky *s)
{
    const double z = s->sundir[2];
    if (overcast(s) || z <= 0.0 || (s->solar_units && s->solar <= 0.0)) {
        s->dosun = 0;
        return;
    }
    if (s->solar_units == -1) {
        s->solar /= 5.98e-5*z;
    } else if (s->solar_units == 0) {
        s->solar = 1.5e9/SUN_EFFICACY * (1.147 - .147/(z > .16 ? z : .16));
        if (s->type == SKY_INTER)
            s->solar *= 0.15;           /* Radiance's own correction */
    }
    s->ground = fma(6e-5/SKY_PI*s->solar, z, s->ground);
}

static void compute(Sky *s, RcBuf *out)
{
    double norm;
    if (s->month)
        sun_from_date(s, out);
    if (!overcast(s) && s->alt > 87.*SKY_PI/180.) {
        rc_warn(NULL, 0, "%s: sun too close to zenith, reducing altitude to 87 degrees",
                s->prog);
        rc_buf_puts(out, "# warning - sun too close to zenith, reducing altitude to 87 degrees\n");
        s->alt = 87.*SKY_PI/180.;
    }
    s->sundir[0] = -sin(s->azi)*cos(s->alt);
    s->sundir[1] = -cos(s->azi)*cos(s->alt);
    s->sundir[2] = sin(s->alt);
    norm = normalization(s);
    zenith_brightness(s, norm);
    s->ground = s->zenith*norm;
    rc_buf_printf(out, "# Ground ambient level: %.1f\n", s->ground);
    sun_brightness(s);
    s->ground *= s->ground_refl;
}

static void print_sky(const Sky *s, RcBuf *out)
{
    const double *d = s->sundir;
    if (s->dosun) {
        rc_buf_printf(out, "\nvoid light solar\n0\n0\n3 %.3e %.3e %.3e\n",
                      s->solar, s->solar, s->solar);
        rc_buf_printf(out, "\nsolar source sun\n0\n0\n4 %f %f %f 0.5\n", d[0], d[1], d[2]);
    }
    rc_buf_puts(out, "\nvoid brightfunc skyfunc\n2 skybr skybright.cal\n0\n");
    if (overcast(s))
        rc_buf_printf(out, "3 %d %.3e %.3e\n", s->type, s->zenith, s->ground);
    else
        rc_buf_printf(out, "7 %d %.3e %.3e %.3e %f %f %f\n", s->type, s->zenith,
                      s->ground, s->F2, d[0], d[1], d[2]);
}

static void print_defaults(const Sky *s, RcBuf *out)
{
    rc_buf_puts(out, "+s\t\t\t\t# Sunny sky with sun\n");
    rc_buf_printf(out, "-g %f\t\t\t# Ground plane reflectance\n", s->ground_refl);
    rc_buf_printf(out, "-t %f\t\t\t# Atmospheric turbidity\n", s->turbidity);
    rc_buf_printf(out, "-a %f\t\t\t# Site latitude (degrees)\n", s->lat*(180/SKY_PI));
    rc_buf_printf(out, "-o %f\t\t\t# Site longitude (degrees)\n", s->lon*(180/SKY_PI));
    rc_buf_printf(out, "-m %f\t\t\t# Standard meridian (degrees)\n", s->meridian*(180/SKY_PI));
}

/* ---- arguments ------------------------------------------------------------------- */

static int use_error(const Sky *s, const char *msg, RcErr *err)
{
    return rc_fail(err, NULL, 0, "%s: use error - %s (usage: %s month day hour [options], "
                   "%s -ang altitude azimuth [options], %s -defaults)",
                   s->prog, msg, s->prog, s->prog, s->prog);
}

static int int_arg(const Sky *s, const char *what, const char *w, int lo, int hi,
                   int *v, RcErr *err)
{
    long n;
    if (w == NULL)
        return rc_fail(err, NULL, 0, "%s: %s needs a value", s->prog, what);
    if (!rc_is_int_word(w))
        return rc_fail(err, NULL, 0, "%s: %s: '%.60s' is not an integer", s->prog, what, w);
    errno = 0;
    n = strtol(w, NULL, 10);
    if (errno || n < lo || n > hi)
        return rc_fail(err, NULL, 0, "%s: bad %s '%.60s' (wants %d..%d)", s->prog, what, w, lo, hi);
    *v = (int)n;
    return 0;
}

/* Is cp, as far as it goes, the zone name z (letters compared without case)? */
static int zone_is(const char *cp, const char *z)
{
    size_t j;
    for (j = 0; cp[j] && z[j]; j++)
        if ((cp[j] & ~0x20) != z[j])
            return 0;
    return cp[j] == '\0' && z[j] == '\0';
}

/* "[+]H[:MM|.frac][ZONE]": sets hour and solar_time; a zone sets the
** meridian (and *zone = 1, so that -m no longer does). */
static int read_hour(Sky *s, const char *hs, int *zone, RcErr *err)
{
    const char *cp = hs, *h0;
    size_t i;
    *zone = 0;
    if ((s->solar_time = *cp == '+'))
        cp++;
    for (h0 = cp; isdigit((unsigned char)*cp); cp++)
        ;
    if (cp - h0 > 9)
        return rc_fail(err, NULL, 0, "%s: bad time format: %s", s->prog, hs);
    if (*cp == ':') {
        const char *m0 = ++cp;
        while (isdigit((unsigned char)*cp))
            cp++;
        if (cp - m0 > 9)
            return rc_fail(err, NULL, 0, "%s: bad time format: %s", s->prog, hs);
        s->hour = strtol(h0, NULL, 10) + strtol(m0, NULL, 10)/60.0;
    } else {
        s->hour = strtod(hs, NULL);
        if (*cp == '.')
            cp++;
        while (isdigit((unsigned char)*cp))
            cp++;
    }
    if (*cp == '\0')
        return 0;
    if (s->solar_time || !isalpha((unsigned char)*cp))
        return rc_fail(err, NULL, 0, "%s: bad time format: %s", s->prog, hs);
    for (i = 0; i < NZONES; i++) {
        if (zone_is(cp, ZONES[i].name)) {
            s->meridian = ZONES[i].meridian * (SKY_PI/180);
            *zone = 1;
            return 0;
        }
    }
    return rc_fail(err, NULL, 0, "%s: unknown time zone: %s (known: YST PST MST CST EST "
                   "AST NST GMT BST CET CEST EET EEST GST IST JST NZST, and their "
                   "daylight forms)", s->prog, cp);
}

/* The value word of option i, or an error. */
static int real_opt(const Sky *s, int argc, char **argv, int *i, double *v, RcErr *err)
{
    const char *opt = argv[*i];
    ++*i;
    return rad_gen_real(s->prog, opt, *i < argc ? argv[*i] : NULL, v, err);
}

static int option(Sky *s, int argc, char **argv, int *i, int zone, RcErr *err)
{
    const char *a = argv[*i];
    double v;
    switch (a[1]) {
    case 's': case 'i':
        s->type = a[1] == 's' ? SKY_CLEAR : SKY_INTER;
        s->dosun = a[0] == '+';
        return 0;
    case 'c': s->type = SKY_OVER; return 0;
    case 'u': s->type = SKY_UNIF; return 0;
    case 'y':
        ++*i;
        return int_arg(s, "-y", *i < argc ? argv[*i] : NULL, -1000000, 1000000, &s->year, err);
    case 'r': case 'R':
        s->solar_units = a[1] == 'R' ? -1 : 1;
        return real_opt(s, argc, argv, i, &s->solar, err);
    case 'b': case 'B':
        s->zenith_units = a[1] == 'B' ? -1 : 1;
        return real_opt(s, argc, argv, i, &s->zenith, err);
    case 't': return real_opt(s, argc, argv, i, &s->turbidity, err);
    case 'g': return real_opt(s, argc, argv, i, &s->ground_refl, err);
    case 'a': case 'o': case 'm':
        if (a[1] == 'm' && zone) {
            ++*i;                       /* a zone on the time wins over -m */
            return 0;
        }
        if (real_opt(s, argc, argv, i, &v, err) < 0)
            return -1;
        *(a[1] == 'a' ? &s->lat : a[1] == 'o' ? &s->lon : &s->meridian) = v * (SKY_PI/180);
        return 0;
    default: {
        char msg[96];
        snprintf(msg, sizeof msg, "unknown option: %.60s", a);
        return use_error(s, msg, err);
    }
    }
}

static int read_args(Sky *s, int argc, char **argv, RcErr *err)
{
    int i, zone = 0;
    if (argc < 4)
        return use_error(s, "arg count", err);
    if (!strcmp(argv[1], "-ang")) {
        double a, z;
        if (rad_gen_real(s->prog, "-ang altitude", argv[2], &a, err) < 0 ||
            rad_gen_real(s->prog, "-ang azimuth", argv[3], &z, err) < 0)
            return -1;
        s->alt = a * (SKY_PI/180);
        s->azi = z * (SKY_PI/180);
        s->month = 0;
    } else {
        if (int_arg(s, "month", argv[1], 1, 12, &s->month, err) < 0 ||
            int_arg(s, "day", argv[2], 1, 31, &s->day, err) < 0 ||
            read_hour(s, argv[3], &zone, err) < 0)
            return -1;
    }
    for (i = 4; i < argc; i++) {
        if (argv[i][0] != '-' && argv[i][0] != '+')
            return use_error(s, "bad option", err);
        if (option(s, argc, argv, &i, zone, err) < 0)
            return -1;
    }
    return 0;
}

static void init(Sky *s, const char *prog)
{
    memset(s, 0, sizeof *s);
    s->prog = prog;
    s->type = SKY_CLEAR;
    s->dosun = 1;
    s->turbidity = 2.45;
    s->ground_refl = 0.2;
    s->lat = 0.66;
    s->lon = 2.13;
    s->meridian = 120.*SKY_DEG;
}

int rad_gensky_main(int argc, char **argv, RcBuf *out, RcErr *err)
{
    const char *prog = argc > 0 ? argv[0] : "gensky";
    const char *base = strrchr(prog, '/');
    Sky s;
    init(&s, base ? base + 1 : prog);
    if (argc == 2 && !strcmp(argv[1], "-defaults")) {
        print_defaults(&s, out);
    } else {
        if (read_args(&s, argc, argv, err) < 0)
            return -1;
        if (s.year && (s.year < 1950 || s.year > 2050))
            rc_warn(NULL, 0, "%s: year should be in range 1950-2050", s.prog);
        if (s.month && !s.solar_time && fabs(s.meridian - s.lon) > 45*SKY_PI/180)
            rc_warn(NULL, 0, "%s: %.1f hours btwn. standard meridian and longitude",
                    s.prog, (s.lon - s.meridian)*12/SKY_PI);
        rad_gen_header(out, argc, argv);
        compute(&s, out);
        print_sky(&s, out);
    }
    if (out->oom)
        return rc_fail(err, NULL, 0, "%s: memory limit reached", s.prog);
    return 0;
}
