set terminal svg size 900,520 dynamic font 'sans,12'
set output 'docs/figures/plants/doublepole-profile.svg'
set title "Performance profile of the final test cost"
set xlabel 'tau (normalised final test cost 1 - c/c0)'
set ylabel 'fraction of repeats above tau'
set key outside right
set grid
plot 'docs/figures/plants/doublepole-profile.dat' index 0 using 1:2 with lines lw 2 lc 1 title 'fd-rprop', \
     'docs/figures/plants/doublepole-profile.dat' index 1 using 1:2 with lines lw 2 lc 2 title 'vpg-rprop', \
     'docs/figures/plants/doublepole-profile.dat' index 2 using 1:2 with lines lw 2 lc 3 title 'enac-gd', \
     'docs/figures/plants/doublepole-profile.dat' index 3 using 1:2 with lines lw 2 lc 4 title 'reinforce-gd', \
     'docs/figures/plants/doublepole-profile.dat' index 4 using 1:2 with lines lw 2 lc 5 title 'vpg-adam', \
     'docs/figures/plants/doublepole-profile.dat' index 5 using 1:2 with lines lw 2 lc 6 title 'vpg-natural', \
     'docs/figures/plants/doublepole-profile.dat' index 6 using 1:2 with lines lw 2 lc 7 title 'enac-natural', \
     'docs/figures/plants/doublepole-profile.dat' index 7 using 1:2 with lines lw 2 lc 8 title 'pgpe', \
     'docs/figures/plants/doublepole-profile.dat' index 8 using 1:2 with lines lw 2 lc 9 title 'ars-v1', \
     'docs/figures/plants/doublepole-profile.dat' index 9 using 1:2 with lines lw 2 lc 10 title 'ars-v2t', \
     'docs/figures/plants/doublepole-profile.dat' index 10 using 1:2 with lines lw 2 lc 11 title 'cmaes'
