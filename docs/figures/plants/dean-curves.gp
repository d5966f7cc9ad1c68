set terminal svg size 900,520 dynamic font 'sans,12'
set output 'docs/figures/plants/dean-curves.svg'
set title "Every method on the plant"
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key bottom right
set grid
set style fill transparent solid 0.2 noborder
plot 'docs/figures/plants/dean-curves.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, 'docs/figures/plants/dean-curves.dat' index 0 using 1:2 with lines lw 2 lc 1 title 'fd-rprop', \
     'docs/figures/plants/dean-curves.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, 'docs/figures/plants/dean-curves.dat' index 1 using 1:2 with lines lw 2 lc 2 title 'vpg-rprop', \
     'docs/figures/plants/dean-curves.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, 'docs/figures/plants/dean-curves.dat' index 2 using 1:2 with lines lw 2 lc 3 title 'enac-gd', \
     'docs/figures/plants/dean-curves.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, 'docs/figures/plants/dean-curves.dat' index 3 using 1:2 with lines lw 2 lc 4 title 'reinforce-gd', \
     'docs/figures/plants/dean-curves.dat' index 4 using 1:3:4 with filledcurves lc 5 notitle, 'docs/figures/plants/dean-curves.dat' index 4 using 1:2 with lines lw 2 lc 5 title 'vpg-adam', \
     'docs/figures/plants/dean-curves.dat' index 5 using 1:3:4 with filledcurves lc 6 notitle, 'docs/figures/plants/dean-curves.dat' index 5 using 1:2 with lines lw 2 lc 6 title 'vpg-natural', \
     'docs/figures/plants/dean-curves.dat' index 6 using 1:3:4 with filledcurves lc 7 notitle, 'docs/figures/plants/dean-curves.dat' index 6 using 1:2 with lines lw 2 lc 7 title 'enac-natural', \
     'docs/figures/plants/dean-curves.dat' index 7 using 1:3:4 with filledcurves lc 8 notitle, 'docs/figures/plants/dean-curves.dat' index 7 using 1:2 with lines lw 2 lc 8 title 'pgpe', \
     'docs/figures/plants/dean-curves.dat' index 8 using 1:3:4 with filledcurves lc 9 notitle, 'docs/figures/plants/dean-curves.dat' index 8 using 1:2 with lines lw 2 lc 9 title 'ars-v1', \
     'docs/figures/plants/dean-curves.dat' index 9 using 1:3:4 with filledcurves lc 10 notitle, 'docs/figures/plants/dean-curves.dat' index 9 using 1:2 with lines lw 2 lc 10 title 'ars-v2t', \
     'docs/figures/plants/dean-curves.dat' index 10 using 1:3:4 with filledcurves lc 11 notitle, 'docs/figures/plants/dean-curves.dat' index 10 using 1:2 with lines lw 2 lc 11 title 'cmaes'
