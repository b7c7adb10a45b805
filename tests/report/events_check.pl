#!/usr/bin/perl
# Checks one run's events (--events) against what else the run wrote (tests/report/events_test.sh):
# every line a JSON object with the common members, cycles and simulated times in order; the
# summary's counts those of the file; the servos' ends the trace's rows, in order; the outputs set
# the --verbose lines of command 14, in order; each statement event at a line of the program that
# holds its statement; every handled fault followed by its handler, and one unhandled fault exactly
# when the run failed; then the counts the program's own expectations give (`KIND=N` arguments).
# Usage: events_check.pl PROGRAM EVENTS TRACE SUMMARY VERBOSE STATUS [KIND=N ...]
use strict;
use warnings;
use JSON::PP;

my ($program, $events_file, $trace_file, $summary_file, $verbose_file, $status, @expected) = @ARGV;
my $name = $program =~ s{.*/}{}r;
my @failures;
sub fail { push @failures, "$name: $_[0]" }
sub slurp { open(my $f, '<', $_[0]) or die "events_check: $_[0]: $!\n"; local $/; my $t = <$f>; close $f; $t }
my @source = split /\n/, slurp($program);

my $json = JSON::PP->new;
my (@events, %counts);
my $n = 0;
for my $line (split /\n/, slurp($events_file)) {
    ++$n;
    my $e = eval { $json->decode($line) };
    if (!$e || ref $e ne 'HASH') { fail("line $n is no JSON object: $line"); next }
    for my $key (qw(seed kind cycle time_s site what)) {
        fail("line $n lacks `$key`") unless exists $e->{$key};
    }
    push @events, $e;
    ++$counts{$e->{kind}};
}
my ($last_cycle, $last_time) = (0, 0);
for my $i (0 .. $#events) {
    my $e = $events[$i];
    fail("event " . ($i + 1) . ": cycle $e->{cycle} after cycle $last_cycle") if $e->{cycle} < $last_cycle;
    $last_cycle = $e->{cycle};
    if (defined $e->{time_s}) {
        fail("event " . ($i + 1) . ": time $e->{time_s} before $last_time") if $e->{time_s} < $last_time - 1e-9;
        $last_time = $e->{time_s};
    }
}

# The summary counts every kind, as the file has them.
my $summary = $json->decode(slurp($summary_file));
for my $kind (keys %{$summary->{events}}) {
    my $in_file = $counts{$kind} // 0;
    fail("the summary counts $summary->{events}{$kind} $kind, the file has $in_file")
        unless $summary->{events}{$kind} == $in_file;
}
for my $kind (keys %counts) { fail("the summary has no count of $kind") unless exists $summary->{events}{$kind} }

# One servo_end per trace row, in the same order: cycle, state, sensor, readings, moves.
my @rows = split /\n/, slurp($trace_file);
my @header = split /,/, shift @rows;
my %column = map { $header[$_] => $_ } 0 .. $#header;
my @ends = grep { $_->{kind} eq 'servo_end' } @events;
fail(scalar(@ends) . " servo_end events, " . scalar(@rows) . " trace rows") unless @ends == @rows;
for my $i (0 .. ($#ends < $#rows ? $#ends : $#rows)) {
    my @r = split /,/, $rows[$i], -1;
    my $e = $ends[$i];
    my $got = join ' ', $e->{cycle}, $e->{pair}{state}, $e->{pair}{sensor}, $e->{readings}, $e->{moves};
    my $want = join ' ', map { $r[$column{$_}] } qw(cycle state sensor readings iterations);
    if ($got ne $want) { fail("servo_end " . ($i + 1) . " is `$got`, its trace row `$want`"); last }
}

# One io_set per output command the cell was sent (--verbose: `14 (set an output) bit 0 ON`).
my @sent = slurp($verbose_file) =~ /14 \(set an output\) bit \d+ (ON|OFF)/g;
my @set = map { $_->{level} } grep { $_->{kind} eq 'io_set' } @events;
fail("io_set events @set, output commands sent @sent") unless "@set" eq "@sent";

# Each statement event at its statement.
my %keyword = (guard_stop => qr/\bUNTIL\b/i, search => qr/\bSEARCH\b/i, io_set => qr/\bSET\b/i,
               retry => qr/\bRETRY\b/i, raise => qr/\bRAISE\b/i, handler => qr/\bON\b/i,
               servo_begin => qr/\bACHIEVING\b|FEED-FORWARD/i, feed_forward => qr/FEED-FORWARD/i);
for my $e (@events) {
    my $kind = $e->{kind};
    my $pattern = $kind eq 'io_wait' ? ($e->{for} eq 'input' ? qr/\bWAIT\s+FOR\b/i : qr/\bWAIT\b/i) : $keyword{$kind};
    next unless $pattern;
    if (!defined $e->{site} || $e->{site} !~ /^(.*):(\d+):(\d+)$/) { fail("$kind has no statement: " . ($e->{site} // 'null')); next }
    my ($file, $line) = ($1, $2);
    next unless $file eq $name || $program =~ /\Q$file\E$/;
    my $text = $source[$line - 1] // '';
    fail("$kind at line $line, which reads `$text`") unless $text =~ $pattern;
}

# A servo names its actuator, a feed-forward says it is one (once `servo of  at START`).
for my $e (grep { $_->{kind} eq 'servo_begin' } @events) {
    my $what = $e->{what} // '';
    fail("servo_begin says `$what`") unless $what =~ /^(servo of \S|feed-forward at \S)/ && $what !~ /  /;
}

# Faults: a handled one is followed by its handler; an unhandled one ends the run.
my $unhandled = 0;
for my $i (0 .. $#events) {
    next unless $events[$i]{kind} eq 'fault';
    if ($events[$i]{handled}) {
        fail("a handled fault is not followed by its handler")
            unless $i < $#events && $events[$i + 1]{kind} eq 'handler' && $events[$i + 1]{fault} eq $events[$i]{fault};
    } else {
        ++$unhandled;
    }
}
fail("$unhandled unhandled faults in a run of exit status $status") unless $unhandled == ($status == 0 ? 0 : 1);

for my $expectation (@expected) {
    my ($kind, $count) = split /=/, $expectation;
    my $got = $counts{$kind} // 0;
    fail("$got $kind events, $count expected") unless $got == $count;
}
if (@failures) { print STDERR "$_\n" for @failures; exit 1 }
print "events_check: $name: ", scalar(@events), " events, ", join(', ', map { "$counts{$_} $_" } sort keys %counts), "\n";
