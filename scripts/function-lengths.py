#!/usr/bin/env python3
"""Rust function lengths: the lines between a function's braces, outside
`#[cfg(test)]` items and tests/ and benches/ folders (issue 19 aims at none
over 120). Comments, strings and char literals are blanked before the braces
are matched.

    python3 scripts/function-lengths.py [--min N] [PATH ...]

prints `lines file:line name` for each function of at least N lines (default
0), longest first; PATH defaults to crates/.
"""
import os, re, signal, sys
signal.signal(signal.SIGPIPE, signal.SIG_DFL)  # quiet under `| head`
FN = re.compile(r'^\s*(?:pub(?:\([^)]*\))?\s+)?(?:const\s+)?(?:async\s+)?(?:unsafe\s+)?(?:extern\s+"[^"]*"\s+)?fn\s+([A-Za-z_][A-Za-z0-9_]*)')
def strip(src):
    # blank out comments, strings and char literals, keep newlines
    out=[];i=0;n=len(src)
    while i<n:
        c=src[i]
        if src.startswith('//',i):
            j=src.find('\n',i); j=n if j<0 else j; out.append(' '*(j-i)); i=j
        elif src.startswith('/*',i):
            j=src.find('*/',i+2); j=n if j<0 else j+2; out.append(re.sub(r'[^\n]',' ',src[i:j])); i=j
        elif c=='r' and re.match(r'r#*"',src[i:i+10]) and (i==0 or not (src[i-1].isalnum() or src[i-1]=='_')):
            m=re.match(r'r(#*)"',src[i:]); h=m.group(1); end='"'+h
            j=src.find(end,i+len(m.group(0))); j=n if j<0 else j+len(end)
            out.append(re.sub(r'[^\n]',' ',src[i:j])); i=j
        elif c=='"':
            j=i+1
            while j<n and src[j]!='"':
                j+=2 if src[j]=='\\' else 1
            out.append(re.sub(r'[^\n]',' ',src[i:j+1])); i=j+1
        elif c=="'":
            m=re.match(r"'(\\.[^']*|[^\\'])'",src[i:])
            if m: out.append(' '*len(m.group(0))); i+=len(m.group(0))
            else: out.append(c); i+=1
        else: out.append(c); i+=1
    return ''.join(out)
def test_ranges(lines):
    rs=[]
    for k,l in enumerate(lines):
        if re.match(r'\s*#\[cfg\(test\)\]',l):
            # next item
            for m in range(k+1,min(k+4,len(lines))):
                if '{' in lines[m] or re.match(r'\s*(pub )?mod ',lines[m]):
                    e=match(lines,m)
                    rs.append((k,e)); break
    return rs
def match(lines,k):
    d=0;seen=False
    for m in range(k,len(lines)):
        for ch in lines[m]:
            if ch=='{': d+=1;seen=True
            elif ch=='}': d-=1
            if seen and d==0: return m
        if not seen and lines[m].rstrip().endswith(';') : return m
    return len(lines)-1
def scan(path):
    src=open(path).read(); lines=strip(src).split('\n')
    tr=test_ranges(lines); res=[]
    for k,l in enumerate(lines):
        m=FN.match(l)
        if not m: continue
        if any(a<=k<=b for a,b in tr): continue
        # find opening brace
        d=0;start=None;end=None;pd=0
        for j in range(k,len(lines)):
            s=lines[j]
            for ch in s:
                if start is None:
                    if ch in '([': pd+=1
                    elif ch in ')]': pd-=1
                    elif ch==';' and pd==0: end=-1;break
                    if ch=='{': start=j;d=1;continue
                else:
                    if ch=='{': d+=1
                    elif ch=='}':
                        d-=1
                        if d==0: end=j;break
            if end is not None: break
        if end is None or end<0: continue
        res.append((end-start-1 if end>start else 0,path,k+1,m.group(1)))
    return res
args=sys.argv[1:];mn=0
if args and args[0]=='--min': mn=int(args[1]);args=args[2:]
if not args: args=['crates']
allr=[]
for a in args:
    for root,_,fs in os.walk(a) if os.path.isdir(a) else [(os.path.dirname(a),None,[os.path.basename(a)])]:
        if '/tests' in root or root.endswith('tests') or '/benches' in root: continue
        for f in fs:
            if f.endswith('.rs'): allr+=scan(os.path.join(root,f))
for r in sorted(allr,reverse=True):
    if r[0]>=mn: print(f"{r[0]:5d} {r[1]}:{r[2]} {r[3]}")
