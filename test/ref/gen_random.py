#!/usr/bin/env python3
# gen_random.py SEED COUNT — differential test of the built-in gensurf, genrev
# and genworm against Radiance's: COUNT random expressions (folding,
# flattening, if/select, user functions, -s) run by both; prints each case
# whose output differs, then "fails N".  Cases where Radiance prints
# "Division by zero" differ on purpose (raycost stops with an error there).
# usage: RADBIN=/path/to/radiance/bin [RAYCOST=build/raycost] test/ref/gen_random.py 1 300
# Run 13:30 18 Dec on seeds 1-3 (1,500 cases): the only differences were
# division-by-zero cases.
import os, random, subprocess, sys
random.seed(int(sys.argv[1]))
B=os.environ['RADBIN'] + '/'; R=os.environ.get('RAYCOST', 'build/raycost')
def num():
    return random.choice(['0','1','2','3','.5','0.25','1e-1','2.5e1','7','10','PI','K','C'])
def ex(d, vars):
    if d <= 0 or random.random() < .2:
        return random.choice(vars + [num()])
    k = random.randrange(12)
    a = ex(d-1, vars); b = ex(d-1, vars)
    if k == 0: return '%s+%s' % (a, b)
    if k == 1: return '%s-%s' % (a, b)
    if k == 2: return '%s*%s' % (a, b)
    if k == 3: return '%s/(1.5+%s*%s)' % (a, b, b)
    if k == 4: return '(%s)' % a
    if k == 5: return '-%s' % random.choice(vars+[num()])
    if k == 6: return '%s^2' % random.choice(vars+[num()])
    if k == 7: return random.choice(['sin','cos','atan','exp','floor','ceil'])+'(%s)' % a
    if k == 8: return 'if(%s,%s,%s)' % (a, b, ex(d-1, vars))
    if k == 9: return 'select(%d,%s,%s)' % (random.randint(1,2), a, b)
    if k == 10: return 'h(%s,%s)' % (a, b)
    return '%s*%s+%s*%s-%s/%s' % (a, num(), b, num(), a, num())
fails = 0
for i in range(int(sys.argv[2])):
    e = "K:%s;C=%s;h(a,b)=%s" % (ex(2, []), ex(2, []), ex(3, ['a','b','K']))
    prog = random.choice(['surf','rev','worm'])
    sm = random.choice([[], ['-s']])
    if prog == 'surf':
        args = ['gensurf','m','n', ex(3,['s','t']), ex(3,['s','t']), ex(3,['s','t']), '3', '4', '-e', e] + sm
    elif prog == 'rev':
        args = ['genrev','m','n', ex(3,['t']), '1.5+t*t+sin(t)/3', '6', '-e', e] + sm
    else:
        args = ['genworm','m','n', ex(3,['t']), ex(3,['t']), ex(3,['t']), '.1+t/9', '5', '-e', e]
    a = subprocess.run([B+args[0]]+args[1:], capture_output=True)
    b = subprocess.run([R]+args, capture_output=True)
    if a.stdout != b.stdout or (a.returncode != 0) != (b.returncode != 0):
        fails += 1
        print('DIFF', args, a.returncode, b.returncode, a.stderr[:200], b.stderr[:200])
print('fails', fails)
