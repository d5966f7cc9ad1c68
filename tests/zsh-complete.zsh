# zsh -f tests/zsh-complete.zsh DIR "LINE|EXPECTED" ...: types each LINE and a TAB into an interactive
# zsh whose fpath starts with DIR (holding _pgbench), and prints "[LINE] -> [what the line became]",
# waiting up to 5 s for it to start with EXPECTED (tests/test_cli.cpp: the zsh completion)
zmodload zsh/zpty
dir=$1; shift
for pair in "$@"; do
  q=${pair%%|*} want=${pair#*|}
  zpty z 'zsh -f -i'
  zpty -w z "fpath=($dir \$fpath); autoload -U compinit; compinit -u -D; PROMPT='> '"
  zpty -w -n z "$q"$'\t'
  all="" line="" tries=0
  while (( tries++ < 50 )); do
    zpty -r -t z chunk 2>/dev/null && all+=$chunk || sleep 0.1
    line=$(print -r -- "${${(f)${all//$'\r'/}}[-1]}" | sed 's/\x1b\[[0-9;?]*[a-zA-Z]//g; s/.\x08//g; s/^.*> //')
    [[ $line == "$want"* ]] && break
  done
  zpty -d z
  print -r -- "[$q] -> [$line]"
done
