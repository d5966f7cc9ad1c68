set terminal svg size 900,520 dynamic font 'sans,12'
set output 'docs/figures/figure3.svg'
set title "Figure 3: FD with gradient ascent and Rprop"
set xlabel 'training episodes'
set ylabel 'mean test cost'
set key bottom right
set grid
set logscale x
set style fill transparent solid 0.2 noborder
plot 'docs/figures/figure3.dat' index 0 using 1:3:4 with filledcurves lc 1 notitle, 'docs/figures/figure3.dat' index 0 using 1:2 with lines lw 2 lc 1 title 'table1-fd-gd-0.01', \
     'docs/figures/figure3.dat' index 1 using 1:3:4 with filledcurves lc 2 notitle, 'docs/figures/figure3.dat' index 1 using 1:2 with lines lw 2 lc 2 title 'table1-fd-gd-0.001', \
     'docs/figures/figure3.dat' index 2 using 1:3:4 with filledcurves lc 3 notitle, 'docs/figures/figure3.dat' index 2 using 1:2 with lines lw 2 lc 3 title 'table1-fd-gd-0.0001', \
     'docs/figures/figure3.dat' index 3 using 1:3:4 with filledcurves lc 4 notitle, 'docs/figures/figure3.dat' index 3 using 1:2 with lines lw 2 lc 4 title 'table1-fd-gd-0.00001', \
     'docs/figures/figure3.dat' index 4 using 1:3:4 with filledcurves lc 5 notitle, 'docs/figures/figure3.dat' index 4 using 1:2 with lines lw 2 lc 5 title 'table1-fd-rprop'
