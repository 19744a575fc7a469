cores: 2
scheduler: greedy
printshellcmds: false
rerun-incomplete: true
